"""Eq. 5 inverted (spec.derived.eq5_readings): the one inverse every backend decodes readings with."""

from __future__ import annotations

import math

from hypothesis import given
from hypothesis import strategies as st

from spec.derived import eq5_constants, eq5_readings
from spec.params import PAPER
from tests.nav_impl.reference import center_distance

N = len(PAPER.sensors)
readings = st.one_of(st.sampled_from([0.0, 5e-324, PAPER.range_max_m]), st.floats(0.0, PAPER.range_max_m))


def _distance(i: int, d: float) -> float:
    return float(center_distance([d if j == i else 1.0 for j in range(N)], PAPER)[i])


@given(i=st.integers(0, N - 1), d=readings)
def test_eq5_readings_invert_eq5_over_the_sensor_range(i: int, d: float) -> None:
    """For every reading in [0, range_max], ends included, the larger preimage of its Eq. 5 distance is that reading."""
    k, c = eq5_constants(PAPER)
    roots = eq5_readings(k[i], c[i], _distance(i, d))
    assert roots is not None
    # D_i is rounded once, and dd/dD = D / (d + c_i) is close to 1 here: a few ulps of D at most.
    assert math.isclose(roots[1], d, rel_tol=4e-16, abs_tol=4 * math.ulp(_distance(i, d)))


@given(i=st.integers(0, N - 1), d=readings)
def test_both_eq5_readings_have_the_distance(i: int, d: float) -> None:
    """Both preimages, the negative one included, map back to the distance they were computed for."""
    k, c = eq5_constants(PAPER)
    target = _distance(i, d)
    lo, hi = eq5_readings(k[i], c[i], target) or (math.nan, math.nan)
    for r in (lo, hi):
        assert math.isclose(math.sqrt(r * r + k[i] + 2.0 * r * c[i]), target, rel_tol=1e-12)
    assert lo <= hi


def test_a_distance_no_reading_reaches_has_no_preimage() -> None:
    """Below the closest point of a sensor's ray to the centre there is no reading (None)."""
    k, c = eq5_constants(PAPER)
    closest = math.sqrt(k[0] - c[0] * c[0])
    assert eq5_readings(k[0], c[0], closest * 0.99) is None
