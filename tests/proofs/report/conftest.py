"""Fixtures for the report tests: hand-built results (rendering only) and one small real check."""

from __future__ import annotations

import io
from pathlib import Path

import pytest

from nav_impl.sim.deadlock import Limits
from proofs.records import (
    Behaviour,
    Details,
    EpisodeLimits,
    FuzzDetails,
    FuzzWitness,
    Inputs,
    Obstacle,
    Point,
    Series,
    SimDetails,
    SimWitness,
    SmtWitness,
    SonarSetup,
    Tally,
    Witness,
)
from proofs.report.evidence import Budget, Evidence
from proofs.results import Result, RunResults, Verdict
from proofs.run.acceptance import Acceptance, judge
from spec.configs import select
from spec.supervisor import supervisor_tree

BUDGET = Budget("fast", proof_timeout_s=5.0, search_timeout_s=5.0, examples=3, seed=0, seeds=1, sensors=("ray",), jobs=1)


def result(
    id_: str = "SUP-PAUSE-ZONE",
    verdict: Verdict = Verdict.proved,
    *,
    kind: str = "smt",
    variant: str | None = "corrected",
    role: str = "requirement",
    statement: str = "a claim",
    witness: Witness | None = None,
    message: str = "",
    details: Details | None = None,
) -> Result:
    """A Result built by hand, for tests of rendering and judging only."""
    if verdict is Verdict.refuted and witness is None:
        witness = WITNESS[kind]
    return Result(id_, kind, variant, role, verdict, 0.5, statement, witness, message, details)


#: A witness of each kind, for hand-built refutations.
WITNESS: dict[str, Witness] = {
    "symbolic": Point.of({"x": 1.0}),
    "smt": SmtWitness(Inputs((0.1,) * 8, 1.0), Behaviour("Forward", "EET"), "real"),
    "fuzz": FuzzWitness(
        "x.json", "clutter", "collision", 3.5, (1.0, 2.0, 0.5), "Forward", 4, 0.0, obstacle="2:circle", sector="gap 3-4"
    ),
    "sim": SimWitness("paper.json", "deadlock", 30.0, (1.0, 2.0, 0.5), "stalled"),
}


def fuzz_details(examples: int = 40, sensor: str = "ray", scenario_file: str = "") -> FuzzDetails:
    """Details of a hand-built campaign."""
    return FuzzDetails(
        property="SIM-NO-COLLISION",
        sensor=sensor,
        sonar=SonarSetup(sensor, 0.0, 1.5, 0.0, 0.0, 0.0, 0.0),
        seed=0,
        examples=examples,
        shrink_episodes=0,
        outcomes=(Tally("reached", examples),),
        families=(Tally("clutter", examples),),
        min_clearance_m=0.1,
        limits=EpisodeLimits(**Limits().to_dict()),
        scenario_file=scenario_file,
    )


def sim_details(digest: str, sensor: str = "ray") -> SimDetails:
    """Details of a hand-built paper experiment."""
    return SimDetails(
        outcome="reached",
        reason="goal",
        time_s=70.0,
        paper_time_s=72.0,
        final_pose=(5.5, 3.5, 3.0),
        paper_final_pose=(5.466, 3.496, 3.066),
        final_distance_to_target_m=0.0,
        min_clearance_m=0.1,
        ticks=700,
        sensor=sensor,
        variant="corrected",
        law="arc",
        policy="sector",
        series=Series((0.0,), (0.0,), (0.0,), (0.0,), (0.0,), (0.0,), ("Forward",)),
        sonar_points_m=(),
        world=(Obstacle("circle", ((1.0, 1.0),), 0.1),),
        start=(0.0, 0.0, 0.0),
        goal=(5.5, 3.5),
        digest=digest,
    )


def evidence(results: list[Result], acceptances: tuple[Acceptance, ...] = ()) -> Evidence:
    """Evidence around hand-built results, with the real trees and parameters of every configuration."""
    from proofs.run.record import environment, params_document

    sel = select("all")
    judgement = judge(tuple(results), acceptances)
    run = RunResults(tuple(results), params_document(sel), "0.1.0", environment(), judged=judgement.record)
    return Evidence(
        run=run,
        judgement=judgement,
        acceptances=acceptances,
        accept_file="accept.toml" if acceptances else None,
        trees={s.config.name: supervisor_tree(s.config.variant, s.config.params) for s in sel},
        budget=BUDGET,
        selection="all",
        only=(),
        command="navproof check --fast",
        started_utc="2026-01-01 00:00:00 UTC",
        wall_seconds=1.0,
    )


#: A small real check: a few obligations of every kind, chosen to be quick.
REAL_ONLY = ("EQ-10", "EQ-12", "EQ-14", "SUP-BRANCH-COVERAGE", "SUP-REACH-*", "SIM-NO-DEADLOCK-RAY", "SIM-PAPER-EXPERIMENT")


@pytest.fixture(scope="session")
def real_run(tmp_path_factory: pytest.TempPathFactory) -> tuple[Evidence, Path]:
    """One small real ``navproof check`` (every configuration, a few obligations), and its report folder."""
    from proofs.cli.check import execute

    out = tmp_path_factory.mktemp("report")
    budget = Budget("fast", proof_timeout_s=60.0, search_timeout_s=60.0, examples=3, seed=0, seeds=1, sensors=("ray",), jobs=2)
    ev = execute(select("all"), budget, out, only=REAL_ONLY, progress_stream=io.StringIO())
    return ev, out
