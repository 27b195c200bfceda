"""The equations section: every symbolic obligation, and the errata as equation / printed / finding
/ witness / corrected, with the MathML each erratum carries (typeset by sympy where it was found)."""

from __future__ import annotations

from collections.abc import Sequence

from proofs.records import Erratum, Formula, SymbolicDetails
from proofs.report.badge import config_name, note, verdict_badge
from proofs.report.document import Block, Code, Inline, Math, Para, Section, Strong, Table, Text
from proofs.report.evidence import Evidence
from proofs.results import Result


def formulas(forms: Sequence[Formula]) -> Text:
    """Printed or corrected forms: MathML where the erratum typeset one (several formulas in one
    math element, separated by semicolons), code for ASCII notation, text for sentences."""
    if forms and all(f.mathml for f in forms):
        inner = '<mo>;</mo><mspace width="1em"/>'.join(f.mathml for f in forms)
        wrapped = inner if len(forms) == 1 else f"<mrow>{inner}</mrow>"
        return (Math(f'<math display="inline">{wrapped}</math>', "; ".join(f.text for f in forms)),)
    out: list[Inline] = []
    for i, f in enumerate(forms):
        if i:
            out.append("; ")
        out.append(Math(f'<math display="inline">{f.mathml}</math>', f.text) if f.mathml else f.text if f.prose else Code(f.text))
    return tuple(out)


def erratum_of(result: Result) -> Erratum | None:
    """The erratum record a symbolic result carries, if any."""
    return result.details.erratum if isinstance(result.details, SymbolicDetails) else None


def equations_section(ev: Evidence) -> Section:
    """Every symbolic obligation, then the errata."""
    sym = [r for r in ev.run.results if r.kind == "symbolic"]
    j = ev.judgement
    blocks: list[Block] = [
        Para(
            (
                "Each equation of the paper is derived from the geometry or the kinematics and compared with its printed "
                "form; obligations about the configurations (footprint, security zone, one-step clearance, the velocity "
                "law in use) are checked at each configuration's parameters.",
            )
        )
    ]
    if not sym:
        blocks.append(Para(("No symbolic obligation ran in this run.",)))
        return Section("equations", "Equations and errata", tuple(blocks))
    rows = tuple(
        (
            (Code(r.id),),
            (config_name(r),),
            (r.role,),
            (verdict_badge(r, j),),
            (r.statement,),
            (Code(note(r)[:160]) if note(r) else "",),
        )
        for r in sym
    )
    blocks.append(
        Table(
            ("obligation", "configuration", "role", "verdict", "statement", "witness / message"),
            rows,
            caption="Symbolic obligations",
        )
    )
    errata = [(r, e) for r in sym if (e := erratum_of(r)) is not None]
    cards: list[Block] = [
        Para(
            (
                f"{len(errata)} erratum record(s), each from a refuted obligation or one that holds "
                "only under a reading the paper does not state.",
            )
        )
    ]
    for r, e in errata:
        card: tuple[tuple[Text, ...], ...] = (
            ((Strong("printed"),), formulas(e.printed)),
            ((Strong("finding"),), (e.finding,)),
            ((Strong("witness"),), (Code(e.witness.line(sep=", ")),)),
            ((Strong("corrected"),), formulas(e.corrected)),
            ((Strong("obligation"),), (Code(r.id), f" ({config_name(r)}) ", verdict_badge(r, j))),
        )
        eq = e.equation
        cards.append(Table(("", ""), card, caption=f"{'Eq. ' if eq[:1].isdigit() else ''}{eq} ({config_name(r)})"))
    if not errata:
        cards = [Para(("No obligation of this run produced an erratum.",))]
    blocks.append(Section("errata", "Errata", tuple(cards)))
    return Section("equations", "Equations and errata", tuple(blocks))
