"""Fixtures for the report tests: hand-built results (rendering only) and one small real check."""

from __future__ import annotations

import io
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import pytest

from proofs.report.evidence import Budget, Evidence
from proofs.results import Result, RunResults, Verdict
from proofs.run.acceptance import Acceptance, judge
from spec.configs import select
from spec.supervisor import supervisor_tree

BUDGET = Budget("fast", proof_timeout_s=5.0, search_timeout_s=5.0, examples=3, seed=0, sensors=("ray",), jobs=1)


def result(
    id_: str = "SUP-PAUSE-ZONE",
    verdict: Verdict = Verdict.proved,
    *,
    kind: str = "smt",
    variant: str | None = "corrected",
    role: str = "requirement",
    statement: str = "a claim",
    witness: Mapping[str, Any] | None = None,
    message: str = "",
    details: Mapping[str, Any] | None = None,
) -> Result:
    """A Result built by hand, for tests of rendering and judging only."""
    if verdict is Verdict.refuted and witness is None:
        witness = {"ranges": [0.1] * 8}
    return Result(id_, kind, variant, role, verdict, 0.5, statement, witness, message, dict(details or {}))


def evidence(results: list[Result], acceptances: tuple[Acceptance, ...] = ()) -> Evidence:
    """Evidence around hand-built results, with the real trees and parameters of every configuration."""
    from proofs.run.record import environment, params_document

    sel = select("all")
    run = RunResults(tuple(results), params_document(sel), "0.1.0", environment())
    return Evidence(
        run=run,
        judgement=judge(run.results, acceptances),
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
    budget = Budget("fast", proof_timeout_s=60.0, search_timeout_s=60.0, examples=3, seed=0, sensors=("ray",), jobs=2)
    ev = execute(select("all"), budget, out, only=REAL_ONLY, progress_stream=io.StringIO())
    return ev, out
