"""The equations section: every symbolic obligation, and the errata as equation / printed / finding
/ witness / corrected, with the MathML each erratum carries (typeset by sympy where it was found)."""

from __future__ import annotations

from collections.abc import Sequence

from proofs.records import Erratum, Formula, Sampling, SymbolicDetails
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


def _sampled_section(sampled: Sequence[tuple[Result, Sampling]], ev: Evidence) -> Section:
    """The implementation checks that rest on samples: how many points, over which spans."""
    rows = tuple(
        (
            (Code(r.id),),
            (config_name(r),),
            (verdict_badge(r, ev.judgement),),
            (str(s.points),),
            (Code(", ".join(f"{d.name} in [{d.low:.4g}, {d.high:.4g}]" for d in s.domain)),),
        )
        for r, s in sampled
    )
    return Section(
        "sampled",
        "Sampled comparisons",
        (
            Para(
                (
                    "These checks evaluate nav_impl and the sympy form of its equation on the same points, among "
                    "them every branch boundary and the floats either side of it. Agreement on every point is "
                    "reported not_refuted: a sample, not a proof; one disagreement refutes, with the point.",
                )
            ),
            Table(
                ("obligation", "configuration", "verdict", "points (fewest per comparison)", "sampled span of each input"),
                rows,
                caption="Comparisons on sampled points",
                numeric=(3,),
            ),
        ),
    )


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
    sampled = [(r, r.details.sampling) for r in sym if isinstance(r.details, SymbolicDetails) and r.details.sampling]
    if sampled:
        blocks.append(_sampled_section(sampled, ev))
    blocks.append(Section("errata", "Errata", tuple(cards)))
    return Section("equations", "Equations and errata", tuple(blocks))
