"""The report's black-box section: a user's Python controller checked by ``check --blackbox``.

Shown when the results hold black-box results (kind ``blackbox``). Each result's details say how it
was decided: ``proof`` (z3 over the function's own source in IEEE doubles) or ``testing``
(hypothesis property tests, closed-loop simulation); the section's first line counts each, and
every row names its evidence beside its verdict, so a ``not_refuted`` test never reads as proved.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from proofs.records import BlackBoxDetails
from proofs.report.badge import note, verdict_badge
from proofs.report.document import Badge, Block, Bullets, Code, Para, Section, Strong, Table, Text
from proofs.results import BLACKBOX, Result
from proofs.run.acceptance import Judgement

#: What each kind of evidence establishes (static prose; the counts beside it are data).
MEANING = {
    "proof": "proved by z3 over the function's own source in IEEE doubles: holds for every input of its domain",
    "testing": "tested by hypothesis property tests or closed-loop episodes of the reference simulator: "
    "not_refuted means no counterexample among the examples run, which is evidence, not a proof",
}


def evidence_of(r: Result) -> str:
    """``proof`` or ``testing``, from the result's details (a black-box result always has them)."""
    assert isinstance(r.details, BlackBoxDetails), r.id
    return r.details.evidence


def blackbox_section(
    results: Sequence[Result], judgement: Judgement, not_applicable: Mapping[str, Mapping[str, str]]
) -> Section | None:
    """The section, or None when no result is a black box's; ``not_applicable`` is, per controller,
    the catalogue properties that do not apply to it with the reason (the results' parameters)."""
    boxes = [r for r in results if r.kind == BLACKBOX]
    if not boxes:
        return None
    proofs = [r for r in boxes if evidence_of(r) == "proof"]
    tests = [r for r in boxes if evidence_of(r) == "testing"]
    controllers = sorted({r.variant or "" for r in boxes})
    first: Text = (
        f"{len(boxes)} black-box result(s) of ",
        *_codes(controllers),
        ": ",
        Strong(f"{len(proofs)} proof"),
        f" ({', '.join(r.id for r in proofs) or 'none'}) and ",
        Strong(f"{len(tests)} testing"),
        f" ({', '.join(r.id for r in tests) or 'none'}).",
    )
    rows = tuple(_row(r, judgement) for r in (*proofs, *tests))
    blocks: list[Block] = [
        Para(first),
        Bullets(tuple((Strong(kind), ": " + MEANING[kind] + ".") for kind in ("proof", "testing"))),
        Table(
            ("property", "controller", "evidence", "method", "verdict", "examples", "witness / message"),
            rows,
            caption="Each black-box result with the kind of evidence behind its verdict",
            numeric=(5,),
        ),
    ]
    skipped: list[Text] = [
        (Code(pid), f" ({name}): {why}") for name in controllers for pid, why in not_applicable.get(name, {}).items()
    ]
    if skipped:
        blocks += [Para(("Not applicable to a black box:",)), Bullets(tuple(skipped))]
    return Section(BLACKBOX, "Black-box controller", tuple(blocks))


def _row(r: Result, judgement: Judgement) -> tuple[Text, ...]:
    assert isinstance(r.details, BlackBoxDetails), r.id
    kind = r.details.evidence
    examples = str(r.details.examples) if kind == "testing" else "every input"
    return (
        (Code(r.id),),
        (r.variant or "",),
        (Badge(kind, "pass" if kind == "proof" else "info"),),
        (r.details.method,),
        (verdict_badge(r, judgement),),
        (examples,),
        (note(r),),
    )


def _codes(names: Sequence[str]) -> list[Code | str]:
    out: list[Code | str] = []
    for i, n in enumerate(names):
        out += [", "] if i else []
        out.append(Code(n))
    return out


__all__ = ["MEANING", "blackbox_section", "evidence_of"]
