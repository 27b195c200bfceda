"""The one range check: numbers in range pass as floats, anything else is one line naming the value."""

from __future__ import annotations

import math
import re

import pytest

from spec.errors import InputError, ParameterError
from spec.ranges import check_fields, checked
from spec.sensors import Sonar


def test_an_integer_in_range_comes_back_as_a_float() -> None:
    """An int inside the range is accepted and returned as a float."""
    got = checked("x_m", 2, 0.0, 5.0, error=ParameterError)
    assert got == 2.0 and isinstance(got, float)


@pytest.mark.parametrize(
    ("value", "why"),
    [
        (True, r"expected a number in \[0\.0, 5\.0\]"),
        ("2", r"expected a number in \[0\.0, 5\.0\]"),
        (math.nan, r"expected a finite number in \[0\.0, 5\.0\]"),
        (math.inf, r"expected a finite number in \[0\.0, 5\.0\]"),
        (5.5, r"out of range \[0\.0, 5\.0\]"),
        (-1e-300, r"out of range \[0\.0, 5\.0\]"),
    ],
)
def test_a_bad_value_is_named_with_the_range(value: object, why: str) -> None:
    """A bool, a string, a non-finite or an out-of-range value raises the given error as name=value!r and the range."""
    with pytest.raises(InputError, match=rf"^limits\.x_m={re.escape(repr(value))}: {why}$"):
        checked("limits.x_m", value, 0.0, 5.0, error=InputError)


def test_an_unbounded_check_only_asks_for_a_finite_number() -> None:
    """Without bounds the message does not print an infinite range."""
    with pytest.raises(ParameterError, match=r"^start\[0\]=nan: expected a finite number$"):
        checked("start[0]", math.nan, error=ParameterError)


def test_fields_are_checked_under_a_prefix() -> None:
    """check_fields checks each named field of an object, the prefix leading the message."""
    sonar = Sonar(x_m=0.1, y_m=7.0, height_m=0.2, delta_rad=0.0)
    with pytest.raises(ParameterError, match=r"^sensors\[3\]\.y_m=7\.0: out of range \[-5\.0, 5\.0\]$"):
        check_fields(sonar, {"x_m": (-5.0, 5.0), "y_m": (-5.0, 5.0)}, ParameterError, prefix="sensors[3].")


def test_an_integer_beyond_every_double_is_a_short_one_line_error() -> None:
    """An integer too large for a double is refused in one short line, not an OverflowError."""
    with pytest.raises(InputError) as exc:
        checked("radius_m", 10**400, 0.0, 1.0, error=InputError)
    assert "finite" in str(exc.value) and len(str(exc.value)) < 120
