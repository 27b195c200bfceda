"""The paper's experiment (Section 4.2) as simulated, beside the paper's own numbers, with Fig. 7-like plots."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

from proofs.records import SimDetails
from proofs.report.badge import config_name, verdict_badge
from proofs.report.document import Block, Code, Figure, Note, Para, Section, Table, Text
from proofs.report.evidence import Evidence
from proofs.report.numbers import value_text
from proofs.results import Result

Figures = Callable[[Sequence[Result]], list[Figure | Note]]

#: Rows of the comparison: label, our number, the paper's number where Section 4.2 reports one.
_ROWS: tuple[tuple[str, Callable[[SimDetails], Any], Callable[[SimDetails], Any] | None], ...] = (
    ("outcome", lambda d: d.outcome, None),
    ("time (s)", lambda d: d.time_s, lambda d: d.paper_time_s),
    ("final pose (x m, y m, theta rad)", lambda d: d.final_pose, lambda d: d.paper_final_pose),
    ("distance from the target at the end (m)", lambda d: d.final_distance_to_target_m, None),
    ("minimum clearance (m)", lambda d: d.min_clearance_m, None),
    ("sonar model", lambda d: d.sensor, None),
    ("control periods", lambda d: d.ticks, None),
    ("why it ended", lambda d: d.reason, None),
)


def _fmt(v: Any) -> str:
    return value_text(v, digits=4, brackets="()")


def _comparison(sims: Sequence[Result], ev: Evidence) -> Table:
    details = [r.details if isinstance(r.details, SimDetails) else None for r in sims]
    first = next((d for d in details if d is not None), None)
    rows: list[tuple[Text, ...]] = [(("verdict",), ("-",), *((verdict_badge(r, ev.judgement),) for r in sims))]
    if first is not None:
        for label, ours, paper in _ROWS:
            theirs = _fmt(paper(first)) if paper is not None else _fmt(None)
            rows.append(((label,), (theirs,), *((_fmt(ours(d)) if d is not None else _fmt(None),) for d in details)))
    return Table(
        ("quantity", "paper (Section 4.2)", *(f"{config_name(r)}: {r.id}" for r in sims)),
        tuple(rows),
        caption="The experiment beside the paper's numbers",
    )


def experiment_section(ev: Evidence, figures: Figures) -> Section:
    """Outcome, time and final pose beside the paper's, then the path, heading and velocity plots."""
    sims = [r for r in ev.run.results if r.kind == "sim"]
    blocks: list[Block] = [
        Para(
            (
                "Section 4.2's run, reconstructed as a world (start (0, 0, 0), target (5.5, 3.5): a sparse zone, a densely "
                "cluttered zone, a narrow passage, and the target surrounded by obstacles) and simulated with each "
                "configuration's controller.",
            )
        )
    ]
    if not sims:
        blocks.append(Para(("The paper's experiment was not simulated in this run.",)))
        return Section("experiment", "The paper's experiment", tuple(blocks))
    blocks.append(_comparison(sims, ev))
    for r in sims:
        if r.message:
            blocks.append(
                Para(
                    (
                        Code(r.id),
                        f" ({config_name(r)}): {r.message}",
                    )
                )
            )
    blocks.extend(figures(sims))
    return Section("experiment", "The paper's experiment", tuple(blocks))
