"""Outcome rates of a Monte-Carlo campaign with Wilson score intervals.

Wilson's interval, unlike the normal approximation, stays inside [0, 1] and is not zero-width at
0 or n events, which is exactly the case of a safety campaign that saw no collision: 0 of 1,000
episodes still gives an upper bound near 0.4 %, not 0.
"""

from __future__ import annotations

import math

from proofs.records import Rate

#: The two-sided 95 % normal quantile.
Z95 = 1.959963984540054


def wilson(count: int, n: int, z: float = Z95) -> tuple[float, float]:
    """The Wilson score interval (low, high) of ``count`` events in ``n`` trials."""
    assert 0 <= count <= n and n > 0, (count, n)
    p = count / n
    denom = 1.0 + z * z / n
    centre = (p + z * z / (2 * n)) / denom
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denom
    # At 0 or n events one end is exactly 0 or 1; rounding would put it just inside.
    low = 0.0 if count == 0 else max(0.0, centre - half)
    high = 1.0 if count == n else min(1.0, centre + half)
    return low, high


def rate(outcome: str, count: int, n: int) -> Rate:
    """How often ``outcome`` happened in ``n`` episodes, with its 95 % Wilson interval."""
    low, high = wilson(count, n)
    return Rate(outcome, count, n, count / n, low, high)


__all__ = ["Z95", "rate", "wilson"]
