"""The paper's experiment (Section 4.2) as simulated, beside the paper's own numbers, with Fig. 7-like plots:
the distribution over generated worlds that satisfy the paper's constraints, each constraint's check
of the shipped world and of the best-matching world and run, and that run against the paper's numbers."""

from __future__ import annotations

import statistics
from collections.abc import Callable, Sequence
from typing import Any

from proofs.records import ConstraintCheck, ReadingRun, Reproduction, SimDetails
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
        caption="Each configuration's best-matching run beside the paper's numbers",
    )


def _spread(xs: Sequence[float]) -> str:
    if not xs:
        return "-"
    return f"median {statistics.median(xs):.4g}, range {min(xs):.4g} to {max(xs):.4g}"


def _distribution(sims: Sequence[Result]) -> list[Block]:
    rows: list[tuple[Text, ...]] = []
    for r in sims:
        rep = r.details.reproduction if isinstance(r.details, SimDetails) else None
        if rep is None:
            continue
        for rr in rep.readings:
            rows.append(_reading_row(config_name(r), rr))
    if not rows:
        return []
    return [
        Table(
            (
                "configuration",
                "v_max reading",
                "reached / worlds",
                "success rate (95 % Wilson interval)",
                "time of the runs that reached (s; paper 72)",
                "final position error (m; paper's pose (5.466, 3.496))",
                "how the others stopped (classified from each run's record)",
                "narrow passage: runs through the doorway; passage leg entered / reached / legs (how legs stopped)",
            ),
            tuple(rows),
            caption="Section 4 as a distribution over generated worlds that satisfy every world constraint",
        )
    ]


def _reading_row(name: str, rr: ReadingRun) -> tuple[Text, ...]:
    rate = rr.reached / rr.worlds if rr.worlds else 0.0
    stops = "; ".join(f"{t.count} {t.name}" for t in rr.stops) or "-"
    return (
        (name,),
        (f"{rr.v_max_mps:g} m/s: {rr.label}",),
        (f"{rr.reached} / {rr.worlds}",),
        (f"{rate:.1%} [{rr.rate_low:.1%}, {rr.rate_high:.1%}]",),
        (_spread(rr.times_s),),
        (_spread(rr.final_pose_errors_m),),
        (stops,),
        (_passage(rr),),
    )


def _passage(rr: ReadingRun) -> str:
    legs = "; ".join(f"{t.count} {t.name}" for t in rr.leg_stops) or "-"
    return f"{rr.entered_pocket} / {rr.worlds}; leg {rr.leg_entered} / {rr.leg_reached} / {rr.leg_runs} ({legs})"


def _checks_table(checks: Sequence[ConstraintCheck], caption: str) -> Table:
    rows = tuple(
        (
            (c.id,),
            (c.basis,),
            (c.status.value,),
            (_fmt(c.measured),),
            (_fmt(c.bound),),
            (c.note,),
            (", ".join(str(n) for n in c.lines),),
        )
        for c in checks
        if c.status.value != "not_applicable"
    )
    return Table(
        ("constraint", "basis", "status", "measured", "bound", "what was measured", "paper lines"), rows, caption=caption
    )


def _constraints(rep: Reproduction) -> list[Block]:
    return [
        Para(
            (
                f"Worlds come from {rep.generator}, seed {rep.seed}: {rep.worlds} worlds kept of {rep.drawn} drawn (a drawn "
                "world that fails a world constraint is discarded). Each constraint names its basis: stated (printed in the "
                "paper), derived (follows from it), reading (navproof's threshold for the paper's word) or estimate "
                "(reported, never used to reject a world). The paper lines are those of the OCR text.",
            )
        ),
        _checks_table(rep.shipped_world_checks, f"The shipped world ({rep.shipped_world}) against the paper's constraints"),
        _checks_table(rep.best_world_checks, f"The best-matching world ({rep.best_world}) against the paper's constraints"),
        _checks_table(rep.best_run_checks, f"Its run ({rep.best_reading}) against the paper's run constraints"),
    ]


def experiment_section(ev: Evidence, figures: Figures) -> Section:
    """The distribution, the constraint checks, the best-matching run beside the paper's numbers,
    then its path, heading and velocity plots."""
    sims = [r for r in ev.run.results if r.kind == "sim"]
    blocks: list[Block] = [
        Para(
            (
                "Section 4.2's run (start (0, 0, 0), target (5.5, 3.5): a sparse zone, a densely cluttered zone, a narrow "
                "passage, and the target surrounded by obstacles), simulated with each configuration's controller at each "
                "reading of the paper's lost v_max and at navproof's own, over generated worlds that satisfy the paper's "
                "constraints.",
            )
        )
    ]
    if not sims:
        blocks.append(Para(("The paper's experiment was not simulated in this run.",)))
        return Section("experiment", "The paper's experiment", tuple(blocks))
    blocks.extend(_distribution(sims))
    reps = [r.details.reproduction for r in sims if isinstance(r.details, SimDetails) and r.details.reproduction is not None]
    if reps:
        blocks.extend(_constraints(reps[0]))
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
