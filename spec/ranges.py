"""The one range check: every loader validates a number against an inclusive range here.

Parameters, sonar rows, sonar models, episode limits and scenario files all reject a value the
same way, with a one-line ``name=value!r`` message that states the allowed range.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

from spec.errors import NavproofError

#: Allowed (inclusive) ranges of named fields.
Ranges = Mapping[str, tuple[float, float]]


def _interval(lo: float, hi: float) -> str:
    return "" if (lo, hi) == (-math.inf, math.inf) else f" in [{lo}, {hi}]"


def checked(name: str, value: object, lo: float = -math.inf, hi: float = math.inf, *, error: type[NavproofError]) -> float:
    """``value`` as a float if it is a finite number (not a bool) in [lo, hi]; else ``error`` naming it."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise error(f"{name}={value!r}: expected a number{_interval(lo, hi)}")
    if not math.isfinite(value):
        raise error(f"{name}={value!r}: expected a finite number{_interval(lo, hi)}")
    if not lo <= value <= hi:
        raise error(f"{name}={value!r}: out of range [{lo}, {hi}]")
    return float(value)


def check_fields(obj: object, ranges: Ranges, error: type[NavproofError], prefix: str = "") -> None:
    """Every field of ``obj`` named in ``ranges`` checked as by ``checked`` (message ``prefix + field``)."""
    for field, (lo, hi) in ranges.items():
        checked(prefix + field, getattr(obj, field), lo, hi, error=error)
