"""The obligation runner: budgets give unknown, crashes give error, never a false proof, and the
display hears every obligation start and end, and a check's progress, in the main process."""

from __future__ import annotations

import os
import time
from collections.abc import Callable

import pytest

from proofs.obligation import Obligation, Outcome
from proofs.records import Behaviour, Inputs, SmtDetails, SmtWitness
from proofs.results import Result, Verdict
from proofs.run import runner
from proofs.run.runner import report_progress, run, run_one


def _ob(check: Callable[[float], Outcome], kind: str = "smt") -> Obligation:
    return Obligation(id="T-1", kind=kind, statement="test claim", role="requirement", variant="corrected", check=check)


def _crashes(budget_s: float) -> Outcome:
    raise ZeroDivisionError("division by zero")


def _sleeps(budget_s: float) -> Outcome:
    time.sleep(30)
    return Outcome(Verdict.proved)


class _Recorder:
    """A display that writes down what it is told, with the process it was told in."""

    def __init__(self) -> None:
        self.events: list[tuple[object, ...]] = []

    def started(self, ob: Obligation) -> None:
        self.events.append(("started", ob.id, os.getpid()))

    def advanced(self, ob: Obligation, done: int, total: int) -> None:
        self.events.append(("advanced", ob.id, done, total, os.getpid()))

    def finished(self, ob: Obligation, result: Result) -> None:
        self.events.append(("finished", ob.id, result.verdict, os.getpid()))

    def tick(self) -> None:
        pass


def _counts(budget_s: float) -> Outcome:
    for done in (1, 2, 3):
        report_progress(done, 3)
    return Outcome(Verdict.proved)


def test_overrun_is_unknown_not_proved(monkeypatch: pytest.MonkeyPatch) -> None:
    """A check that overruns its budget is killed and reported unknown with the time spent."""
    monkeypatch.setattr(runner, "GRACE_S", 0.1)
    r = run_one(_ob(_sleeps), budget_s=0.2)
    assert r.verdict is Verdict.unknown and "timeout" in r.message and r.seconds >= 0.2


def test_crash_is_error() -> None:
    """An exception inside a check becomes an error verdict naming the exception."""
    r = run_one(_ob(_crashes), budget_s=5)
    assert r.verdict is Verdict.error and "ZeroDivisionError" in r.message


def test_dead_check_process_is_error() -> None:
    """A check process that dies without answering is an error, not a timeout."""
    r = run_one(_ob(lambda b: os._exit(3)), budget_s=30)
    assert r.verdict is Verdict.error and "exit code 3" in r.message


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


def test_display_hears_start_progress_and_end_in_this_process() -> None:
    """A serial run tells the display, here, that the check started, each progress report, and the end."""
    shown = _Recorder()
    [r] = run([_ob(_counts)], lambda ob: 10.0, jobs=1, display=shown)
    here = os.getpid()
    assert r.verdict is Verdict.proved and shown.events == [
        ("started", "T-1", here),
        ("advanced", "T-1", 1, 3, here),
        ("advanced", "T-1", 2, 3, here),
        ("advanced", "T-1", 3, 3, here),
        ("finished", "T-1", Verdict.proved, here),
    ]


def test_progress_outside_the_runner_is_ignored() -> None:
    """A check called directly, not under the runner, may report progress to no one."""
    assert _counts(1.0).verdict is Verdict.proved


def test_no_obligations_is_no_results() -> None:
    """An empty run starts no lane and returns no result."""
    assert run([], lambda ob: 1.0, jobs=2) == []
