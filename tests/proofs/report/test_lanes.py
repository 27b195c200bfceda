"""Parallel lanes: results come back in obligation order, a crash stays one error result, and a
lane that dies costs only the obligation it was running."""

from __future__ import annotations

import multiprocessing.util
import os
import signal
import time
from collections.abc import Callable
from types import FrameType

import pytest

from proofs.obligation import Obligation, Outcome
from proofs.results import Result, Verdict
from proofs.run import runner
from proofs.run.runner import run


def _ob(i: int, check: Callable[[float], Outcome]) -> Obligation:
    return Obligation(f"T-{i}", "smt", "claim", "requirement", "corrected", check)


def _slow_first(i: int) -> Callable[[float], Outcome]:
    def check(budget_s: float) -> Outcome:
        time.sleep(0.3 if i == 0 else 0.0)
        return Outcome(Verdict.proved, message=str(i))

    return check


def _crashes(budget_s: float) -> Outcome:
    raise ZeroDivisionError("division by zero")


def _kills_its_lane(budget_s: float) -> Outcome:
    os.kill(os.getppid(), signal.SIGKILL)  # the check's parent is the lane running it
    time.sleep(5)  # the orphaned check lives on a while, so the lane's death must be seen without it
    return Outcome(Verdict.proved)


class _Finished:
    def __init__(self) -> None:
        self.ids: list[str] = []

    def started(self, ob: Obligation) -> None:
        pass

    def advanced(self, ob: Obligation, done: int, total: int) -> None:
        pass

    def finished(self, ob: Obligation, result: Result) -> None:
        self.ids.append(result.id)

    def tick(self) -> None:
        pass


def test_results_in_obligation_order() -> None:
    """With two lanes and a slow first obligation, results still come back in input order."""
    obs = [_ob(i, _slow_first(i)) for i in range(4)]
    shown = _Finished()
    out = run(obs, lambda ob: 10.0, jobs=2, display=shown)
    assert [r.message for r in out] == ["0", "1", "2", "3"] and sorted(shown.ids) == [f"T-{i}" for i in range(4)]


def test_crash_is_one_error() -> None:
    """A check that raises is an error result; the other obligations still run."""
    obs = [_ob(0, _crashes), _ob(1, _slow_first(1))]
    out = run(obs, lambda ob: 10.0, jobs=2)
    assert [r.verdict for r in out] == [Verdict.error, Verdict.proved]


def test_dead_lane_is_one_error_and_the_run_goes_on() -> None:
    """A lane killed mid-check gives its obligation an error result; a new lane runs the rest."""
    obs = [_ob(0, _kills_its_lane), *(_ob(i, _slow_first(i)) for i in (1, 2))]
    out = run(obs, lambda ob: 10.0, jobs=1)
    assert [r.verdict for r in out] == [Verdict.error, Verdict.proved, Verdict.proved]
    assert "worker lane died" in out[0].message


def _interrupted(signum: int, frame: FrameType | None) -> None:
    raise KeyboardInterrupt


def _ctrl_c_in_first_wait(*args: object, **kwargs: object) -> list[object]:
    # Ctrl-C reaches the main process in its first wait, while every lane is still starting.
    # Raised here rather than by a timer: a timer's signal can land in a finaliser or an at-fork
    # hook, where Python swallows the exception, and the run would never be interrupted.
    raise KeyboardInterrupt


def test_stop_while_lanes_start_prints_no_traceback(monkeypatch: pytest.MonkeyPatch, capfd: pytest.CaptureFixture[str]) -> None:
    """Lanes stopped while still starting neither run the caller's handlers nor print a traceback."""
    # Every lane is still inside multiprocessing's start-up when the run is interrupted.
    monkeypatch.setattr(multiprocessing.util, "_close_stdin", lambda: time.sleep(1.0))
    monkeypatch.setattr(runner, "wait", _ctrl_c_in_first_wait)
    previous = {s: signal.signal(s, _interrupted) for s in (signal.SIGTERM, signal.SIGINT)}
    try:
        with pytest.raises(KeyboardInterrupt):
            run([_ob(i, _slow_first(i)) for i in range(4)], lambda ob: 10.0, jobs=2)
    finally:
        for s, handler in previous.items():
            signal.signal(s, handler)
    assert "Traceback" not in capfd.readouterr().err
