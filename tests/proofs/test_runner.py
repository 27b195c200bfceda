"""The obligation runner: budgets give unknown, crashes give error, never a false proof."""

from __future__ import annotations

import time

from proofs.obligation import Obligation, Outcome
from proofs.records import Behaviour, Inputs, SmtDetails, SmtWitness
from proofs.results import Verdict
from proofs.run.runner import run_all, run_one


def _ob(check, kind: str = "smt") -> Obligation:
    return Obligation(id="T-1", kind=kind, statement="test claim", role="requirement", variant="corrected", check=check)


def _sleeps(budget_s: float) -> Outcome:
    time.sleep(30)
    return Outcome(Verdict.proved)


def test_overrun_is_unknown_not_proved() -> None:
    """A check that overruns its budget is killed and reported unknown with the time spent."""
    r = run_one(_ob(_sleeps), budget_s=0.2)
    assert r.verdict is Verdict.unknown and "timeout" in r.message and r.seconds >= 0.2


def test_crash_is_error() -> None:
    """An exception inside a check becomes an error verdict naming the exception."""
    r = run_one(_ob(lambda b: 1 / 0), budget_s=5)
    assert r.verdict is Verdict.error and "ZeroDivisionError" in r.message


def test_refutation_without_witness_is_error() -> None:
    """A refuted outcome without a witness is a toolkit bug, reported as error."""
    r = run_one(_ob(lambda b: Outcome(Verdict.refuted)), budget_s=5)
    assert r.verdict is Verdict.error


def test_search_cannot_prove() -> None:
    """A fuzz check that claims 'proved' is reported as error, never as proved."""
    r = run_one(_ob(lambda b: Outcome(Verdict.proved), kind="fuzz"), budget_s=5)
    assert r.verdict is Verdict.error


def test_outcome_details_survive_the_process_boundary() -> None:
    """Witness and details computed in the child arrive intact in the Result."""
    witness = SmtWitness(Inputs((0.1,) * 8, 1.0), Behaviour("Forward", "EET"), "real")
    out = Outcome(Verdict.refuted, witness=witness, details=SmtDetails(questions=3, semantics=("real",)))
    r = run_one(_ob(lambda b: out), budget_s=5)
    assert r.verdict is Verdict.refuted and r.witness == witness and r.details == SmtDetails(questions=3, semantics=("real",))


def test_run_all_reports_progress_before_and_after() -> None:
    """The progress callback sees each obligation once before (None) and once after (a Result)."""
    seen = []
    run_all([_ob(lambda b: Outcome(Verdict.proved))], 5, progress=lambda ob, i, n, r: seen.append(r is None))
    assert seen == [True, False]
