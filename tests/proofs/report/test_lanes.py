"""Parallel lanes: results come back in obligation order, and a crash stays one error result."""

from __future__ import annotations

import time

from proofs.obligation import Obligation, Outcome
from proofs.results import Verdict
from proofs.run.lanes import run_lanes


def _ob(i: int, check) -> Obligation:
    return Obligation(f"T-{i}", "smt", "claim", "requirement", "corrected", check)


def _slow_first(i: int):
    def check(budget_s: float) -> Outcome:
        time.sleep(0.3 if i == 0 else 0.0)
        return Outcome(Verdict.proved, message=str(i))

    return check


def test_results_in_obligation_order() -> None:
    """With two lanes and a slow first obligation, results still come back in input order."""
    obs = [_ob(i, _slow_first(i)) for i in range(4)]
    seen: list[str] = []
    out = run_lanes(obs, lambda ob: 10.0, 2, lambda ob: None, lambda ob, r: seen.append(r.id))
    assert [r.message for r in out] == ["0", "1", "2", "3"] and sorted(seen) == [f"T-{i}" for i in range(4)]


def test_crash_is_one_error() -> None:
    """A check that raises is an error result; the other obligations still run."""
    obs = [_ob(0, lambda b: 1 / 0), _ob(1, _slow_first(1))]
    out = run_lanes(obs, lambda ob: 10.0, 2, lambda ob: None, lambda ob, r: None)
    assert [r.verdict for r in out] == [Verdict.error, Verdict.proved]
