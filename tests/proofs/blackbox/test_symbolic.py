"""The symbolic mode: z3 over a pure-arithmetic black box's own source."""

from __future__ import annotations

from pathlib import Path

import pytest

from proofs.blackbox.check import check_box
from proofs.blackbox.evidence import BlackBoxResult
from proofs.blackbox.function import BlackBox, as_call, black_box
from proofs.blackbox.symbolic import prove_property, symbolic_run
from proofs.results import Verdict
from proofs.smt.interpret import UnsupportedCode
from spec.commands import BY_ID
from spec.params import CORRECTED
from tests.proofs.blackbox.conftest import bugged

V_MAX = 0.3


def clamped(readings: tuple[float, ...], goal: tuple[float, float], pose: tuple[float, float, float]) -> tuple[float, float]:
    """Drive at a speed from the first reading, clamped into [0, V_MAX]; NaN stops."""
    v = readings[0] * 0.1
    if not (v <= V_MAX):
        v = V_MAX
    if not (v >= 0.0):
        v = 0.0
    return v, 0.0


def divides(readings: tuple[float, ...], goal: tuple[float, float], pose: tuple[float, float, float]) -> tuple[float, float]:
    """Speed inversely proportional to a reading: raises on a reading of 0."""
    v = 0.01 / readings[3]
    if not (abs(v) <= V_MAX):
        v = V_MAX
    return v, 0.0


def loops(readings: tuple[float, ...], goal: tuple[float, float], pose: tuple[float, float, float]) -> tuple[float, float]:
    """A for loop: outside what the symbolic mode runs."""
    v = 0.0
    for r in readings:
        v = v + 0.0 * r
    return v, 0.0


def _prove(box: BlackBox, pid: str) -> BlackBoxResult | str:
    return prove_property(box, BY_ID[pid], symbolic_run(box), check_s=60.0)


def test_clamped_speed_is_proved_bounded() -> None:
    """A clamped command is proved within the bounds for every double (z3), not tested."""
    r = _prove(black_box(clamped, CORRECTED), "CMD-BOUNDED")
    assert isinstance(r, BlackBoxResult) and r.verdict is Verdict.proved and r.evidence == "proof"


def test_example_invalid_stop_is_proved(example: BlackBox) -> None:
    """The shipped example is proved to stop on every invalid reading."""
    r = _prove(example, "CMD-INVALID-STOP")
    assert isinstance(r, BlackBoxResult) and r.verdict is Verdict.proved


def test_planted_creeping_stop_is_refuted_by_z3(tmp_path: Path) -> None:
    """A copy whose stop on an invalid reading still turns is refuted by z3 with a witness that replays."""
    box = bugged(tmp_path, "creeping-stop")
    r = _prove(box, "CMD-INVALID-STOP")
    assert isinstance(r, BlackBoxResult) and r.verdict is Verdict.refuted and r.method == "z3"
    assert r.witness is not None and r.witness.replayed
    w = r.witness
    assert box.command(as_call(w.readings, w.goal, w.pose)) != (0.0, 0.0)


def test_division_by_a_reading_is_refuted_as_a_raise() -> None:
    """z3 finds the reading of 0 on which the function raises ZeroDivisionError: a finding."""
    r = _prove(black_box(divides, CORRECTED), "CMD-BOUNDED")
    assert isinstance(r, BlackBoxResult) and r.verdict is Verdict.refuted
    assert r.witness is not None and "ZeroDivisionError" in r.witness.problem


def test_unsupported_construct_is_named() -> None:
    """A for loop is outside the symbolic subset: UnsupportedCode, not a wrong answer."""
    with pytest.raises(UnsupportedCode):
        symbolic_run(black_box(loops, CORRECTED))


def test_unsupported_function_falls_back_to_testing() -> None:
    """check_box tests what it cannot symbolise and says so in the verdict message."""
    report = check_box(black_box(loops, CORRECTED), examples=20, episodes=0)
    bounded = next(r for r in report.results if r.id == "CMD-BOUNDED")
    assert bounded.method == "hypothesis" and "tested instead" in bounded.message
