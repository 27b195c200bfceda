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

#: Accepted scenario geometry (metres, radians): every obstacle coordinate and the start and
#: goal positions, the start heading, a circle's radius, a segment's or polygon edge's length, a
#: polygon's vertex count and area. A kilometre-scale world keeps every product the queries form
#: far from overflow; the micrometre floor keeps every 1/length and every clearance finite.
WORLD: dict[str, tuple[float, float]] = {
    "coordinate_m": (-1000.0, 1000.0),
    "heading_rad": (-2.0 * math.pi, 2.0 * math.pi),
    "radius_m": (1e-6, 1000.0),
    "length_m": (1e-6, math.inf),
    "vertices": (3, 1000),
    "area_m2": (1e-12, math.inf),
}


def _interval(lo: float, hi: float) -> str:
    return "" if (lo, hi) == (-math.inf, math.inf) else f" in [{lo}, {hi}]"


def checked(name: str, value: object, lo: float = -math.inf, hi: float = math.inf, *, error: type[NavproofError]) -> float:
    """``value`` as a float if it is a finite number (not a bool) in [lo, hi]; else ``error`` naming it."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise error(f"{name}={value!r}: expected a number{_interval(lo, hi)}")
    try:
        number = float(value)
    except OverflowError:  # an integer beyond every double
        text = repr(value)
        raise error(f"{name}={text[:40]}...: expected a finite number{_interval(lo, hi)}") from None
    if not math.isfinite(number):
        raise error(f"{name}={value!r}: expected a finite number{_interval(lo, hi)}")
    if not lo <= number <= hi:
        raise error(f"{name}={value!r}: out of range [{lo}, {hi}]")
    return number


def check_fields(obj: object, ranges: Ranges, error: type[NavproofError], prefix: str = "") -> None:
    """Every field of ``obj`` named in ``ranges`` checked as by ``checked`` (message ``prefix + field``)."""
    for field, (lo, hi) in ranges.items():
        checked(prefix + field, getattr(obj, field), lo, hi, error=error)
