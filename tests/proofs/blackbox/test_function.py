"""Loading and probing a black box: one-line errors for a malformed controller, faults as findings."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from proofs.blackbox.function import BlackBoxError, ControllerFault, as_call, black_box, load_function
from spec.params import CORRECTED


def _error(spec: str) -> str:
    with pytest.raises(BlackBoxError) as info:
        black_box(load_function(spec), CORRECTED, spec)
    return str(info.value)


def test_missing_module_is_one_line() -> None:
    """A module that does not exist is a one-line error naming it."""
    msg = _error("no_such_module_xyz:decide")
    assert "'no_such_module_xyz' not found" in msg and "\n" not in msg


def test_missing_file_is_an_error(tmp_path: Path) -> None:
    """A .py path that does not exist is an error naming the file."""
    assert "no file" in _error(f"{tmp_path}/absent.py:decide")


def test_missing_attribute_is_an_error() -> None:
    """A module without the named function is an error naming the attribute."""
    assert "no attribute 'nope'" in _error("math:nope")


def test_not_callable_is_an_error() -> None:
    """A module attribute that is not callable is an error."""
    assert "not callable" in _error("math:pi")


def test_wrong_signature_is_an_error() -> None:
    """A function that cannot take (readings, goal, pose) is an error."""

    def two(readings: object, goal: object) -> tuple[float, float]:
        return 0.0, 0.0

    with pytest.raises(BlackBoxError, match="cannot be called as decide"):
        black_box(two, CORRECTED)


def test_wrong_return_shape_is_an_error() -> None:
    """A function that returns three numbers on the probe input is an error."""
    with pytest.raises(BlackBoxError, match="not a pair"):
        black_box(lambda r, g, p: (0.0, 0.0, 0.0), CORRECTED)


def test_raising_on_the_probe_is_an_error() -> None:
    """A function that raises on the nominal probe input is an error naming the exception."""

    def broken(readings: object, goal: object, pose: object) -> tuple[float, float]:
        raise KeyError("state")

    with pytest.raises(BlackBoxError, match="raised KeyError"):
        black_box(broken, CORRECTED)


def test_raise_after_the_probe_is_a_fault_with_its_input() -> None:
    """A function that raises on some later input gives a ControllerFault carrying that input."""

    def fragile(readings: tuple[float, ...], goal: object, pose: object) -> tuple[float, float]:
        return 1.0 / min(readings), 0.0

    box = black_box(fragile, CORRECTED)
    call = as_call([0.0] * 8, (1.0, 0.0), (0.0, 0.0, 0.0))
    with pytest.raises(ControllerFault) as info:
        box.command(call)
    assert info.value.call == call and "ZeroDivisionError" in info.value.problem


def test_nan_command_is_a_value_not_a_fault() -> None:
    """A NaN command is returned for the properties to judge, not treated as a malformed return."""
    box = black_box(lambda r, g, p: (math.nan, 0.0), CORRECTED)
    assert math.isnan(box([1.0] * 8, (1.0, 0.0), (0.0, 0.0, 0.0))[0])
