"""The paper's experiment (Section 4.2) as simulated, beside the paper's own numbers, with Fig. 7-like plots."""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from typing import Any

from proofs.report.badge import config_name, verdict_badge
from proofs.report.document import Block, Code, Figure, Note, Para, Section, Table, Text
from proofs.report.evidence import Evidence
from proofs.report.numbers import value_text
from proofs.results import Result

Figures = Callable[[Sequence[Result]], list[Figure | Note]]

#: Rows of the comparison: (label, key in the result's details); the paper's number, where it
#: reports one, is under ``paper_<key>`` in the same details.
_ROWS = (
    ("outcome", "outcome"),
    ("time (s)", "time_s"),
    ("final pose (x m, y m, theta rad)", "final_pose"),
    ("distance from the target at the end (m)", "final_distance_to_target_m"),
    ("minimum clearance (m)", "min_clearance_m"),
    ("sonar model", "sensor"),
    ("control periods", "ticks"),
    ("why it ended", "reason"),
)


def paper_numbers(r: Result) -> Mapping[str, Any]:
    """The paper's reported numbers the result carries for comparison (``paper_*`` keys)."""
    return {k.removeprefix("paper_"): v for k, v in r.details.items() if k.startswith("paper_")}


def _fmt(v: Any) -> str:
    return value_text(v, digits=4, brackets="()")


def _comparison(sims: Sequence[Result], ev: Evidence) -> Table:
    paper = next((paper_numbers(r) for r in sims if paper_numbers(r)), {})
    rows: list[tuple[Text, ...]] = [(("verdict",), ("-",), *((verdict_badge(r, ev.judgement),) for r in sims))]
    for label, key in _ROWS:
        if not any(key in r.details for r in sims) and key not in paper:
            continue
        rows.append(((label,), (_fmt(paper.get(key)),), *((_fmt(r.details.get(key)),) for r in sims)))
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
