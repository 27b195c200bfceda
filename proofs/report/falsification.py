"""The falsification section: campaign counts per (variant, sonar model), and every counterexample
with its scenario file and trajectory plot."""

from __future__ import annotations

import shlex
from collections.abc import Callable, Sequence
from pathlib import PurePath
from typing import Any

from proofs.records import CampaignDetails, FuzzDetails, FuzzWitness, SimDetails
from proofs.report.badge import config_name, note, verdict_badge
from proofs.report.document import Block, Code, Figure, Link, Note, Para, Section, Table, Text
from proofs.report.evidence import Evidence
from proofs.report.numbers import value_text
from proofs.results import Result, Verdict

Plot = Callable[[Result], Figure | Note | None]


def sonar_of(result: Result) -> str | None:
    """The sonar model a falsification or simulation result ran with, if it says."""
    if isinstance(result.details, (FuzzDetails, SimDetails)):
        return result.details.sensor
    return None


def examples_of(r: Result) -> int | None:
    """How many examples a campaign tried, as its details record."""
    return r.details.examples if isinstance(r.details, FuzzDetails) else None


def _published_path(r: Result, ev: Evidence, scen: str) -> str:
    """Where a counterexample's scenario file was published, as a path from the check's folder."""
    if isinstance(r.details, FuzzDetails) and r.details.scenario_file:
        return r.details.scenario_file
    return f"{ev.scenario_dir}/{scen}"


def scenario_of(r: Result) -> str | None:
    """The file name of the scenario a counterexample was saved as, if any."""
    if isinstance(r.details, FuzzDetails) and r.details.scenario_file:
        return PurePath(r.details.scenario_file).name
    if isinstance(r.witness, FuzzWitness):
        return r.witness.scenario
    return None


def _collision_rate(r: Result, ev: Evidence) -> str:
    """The Monte-Carlo collision rate of the same configuration and sonar model, beside a search."""
    for m in ev.run.results:
        d = m.details
        if isinstance(d, CampaignDetails) and m.variant == r.variant and d.sensor == sonar_of(r):
            c = d.rate("collision")
            return "-" if c is None else c.line().removeprefix("collision ")
    return "-"


def _campaign_rows(fuzz: Sequence[Result], ev: Evidence) -> tuple[tuple[Text, ...], ...]:
    rows = []
    for r in fuzz:
        scen = scenario_of(r)
        n = examples_of(r)
        rows.append(
            (
                (config_name(r),),
                (sonar_of(r) or "-",),
                (Code(r.id),),
                (verdict_badge(r, ev.judgement),),
                (str(n) if n is not None else "-",),
                (_seeds(r),),
                (_collision_rate(r, ev) if r.id.startswith("SIM-NO-COLLISION") else "-",),
                (f"{r.seconds:.1f}",),
                (Link(scen, f"{ev.scenario_dir}/{scen}"),) if scen else ("-",),
            )
        )
    return tuple(rows)


def _seeds(r: Result) -> str:
    """The verdict over the seeds searched (``stable: refuted at 10/10 seeds ...``), or "-"."""
    st = r.details.stability if isinstance(r.details, FuzzDetails) else None
    return "-" if st is None else st.line()


def _counts(fuzz: Sequence[Result]) -> Table:
    keys: list[tuple[str, str]] = []
    for r in fuzz:
        k = (config_name(r), sonar_of(r) or "-")
        if k not in keys:
            keys.append(k)
    rows = []
    for variant, sonar in keys:
        rs = [r for r in fuzz if (config_name(r), sonar_of(r) or "-") == (variant, sonar)]
        rows.append(
            (
                (variant,),
                (sonar,),
                (str(len(rs)),),
                (str(sum(examples_of(r) or 0 for r in rs)),),
                (str(sum(r.verdict is Verdict.refuted for r in rs)),),
                (str(sum(r.verdict is Verdict.not_refuted for r in rs)),),
                (str(sum(r.verdict in (Verdict.unknown, Verdict.error) for r in rs)),),
            )
        )
    return Table(
        ("variant", "sonar model", "properties", "examples", "refuted", "not refuted", "undecided"),
        tuple(rows),
        caption="Counts per (variant, sonar model)",
        numeric=(2, 3, 4, 5, 6),
    )


def _counterexample(r: Result, ev: Evidence, plot: Plot) -> Section:
    scen = scenario_of(r)
    blocks: list[Block] = [
        Para(
            (
                verdict_badge(r, ev.judgement),
                " ",
                r.statement,
            )
        )
    ]
    if r.message:
        blocks.append(Para((r.message,)))
    facts: list[tuple[str, Any]] = [("witness", note(r))]
    if isinstance(r.witness, FuzzWitness):
        facts += [("outcome", r.witness.outcome), ("time_s", r.witness.time_s)]
    if isinstance(r.details, FuzzDetails):
        facts += [("min_clearance_m", r.details.min_clearance_m), ("seed", r.details.seed), ("examples", r.details.examples)]
        if r.details.stability is not None:
            facts.append(("over seeds", r.details.stability.line()))
    if scen:
        facts.append(("scenario file", scen))
    rows = tuple(((k,), (Link(str(v), f"{ev.scenario_dir}/{v}") if k == "scenario file" else Code(_fmt(v)),)) for k, v in facts)
    blocks.append(Table(("", ""), rows))
    if scen:
        blocks.append(
            Para(
                (
                    "Replay with ",
                    # The saved path as published (under --out, from where check ran), not the
                    # report-relative link, so the command works where the check's command did.
                    Code(f"navproof replay {shlex.quote(_published_path(r, ev, scen))}"),
                    ".",
                )
            )
        )
    fig = plot(r)
    if fig is not None:
        blocks.append(fig)
    sonar = sonar_of(r)
    title = f"{r.id} — {config_name(r)}" + (f", {sonar} sonar" if sonar else "")
    return Section(f"cex-{r.id}-{config_name(r)}-{sonar or 'x'}".lower(), title, tuple(blocks))


def _montecarlo(mc: Sequence[Result], ev: Evidence) -> Table:
    """Every Monte-Carlo campaign: its verdict and each outcome's rate with its 95 % Wilson interval."""
    rows = []
    for r in mc:
        assert isinstance(r.details, CampaignDetails)
        d = r.details
        rates = "; ".join(x.line() for x in d.rates)
        worst = ", ".join(f"#{e.index} {e.outcome} {e.min_clearance_m:.3f} m" for e in d.worst[:3])
        rows.append(((config_name(r),), (d.sensor,), (Code(r.id),), (verdict_badge(r, ev.judgement),), (rates,), (worst,)))
    return Table(
        (
            "variant",
            "sonar model",
            "campaign",
            "verdict",
            "outcome rates [95 % Wilson interval]",
            "worst episodes (least clearance)",
        ),
        tuple(rows),
        caption="Monte-Carlo campaigns: independent episodes in random worlds of the same families",
    )


def _fmt(v: Any) -> str:
    return value_text(v)


def falsification_section(ev: Evidence, plot: Plot) -> Section:
    """Counts per campaign, then one subsection per counterexample."""
    fuzz = [r for r in ev.run.results if r.kind == "fuzz"]
    blocks: list[Block] = [
        Para(
            (
                "hypothesis draws worlds (clutter, walls and corridors, narrow passages, U-shaped traps, thin poles between "
                "beams, a goal surrounded by obstacles), starts and goals, and runs closed-loop episodes of the controller "
                "compiled from the rule tree in the kinematic simulator, searching for a collision or a deadlock.",
            )
        )
    ]
    if not fuzz:
        blocks.append(Para(("No falsification campaign ran in this run.",)))
        return Section("falsification", "Falsification", tuple(blocks))
    blocks.append(_counts(fuzz))
    blocks.append(
        Table(
            (
                "variant",
                "sonar model",
                "property",
                "verdict",
                "examples",
                "over seeds",
                "Monte-Carlo collision rate (95 %)",
                "seconds",
                "scenario",
            ),
            _campaign_rows(fuzz, ev),
            caption="Every campaign",
        )
    )
    mc = [r for r in ev.run.results if isinstance(r.details, CampaignDetails)]
    if mc:
        blocks.append(_montecarlo(mc, ev))
    cex = [r for r in fuzz if r.verdict is Verdict.refuted]
    if cex:
        blocks.append(
            Section("counterexamples", f"Counterexamples ({len(cex)})", tuple(_counterexample(r, ev, plot) for r in cex))
        )
    else:
        blocks.append(Para(("No campaign found a counterexample.",)))
    return Section("falsification", "Falsification", tuple(blocks))
