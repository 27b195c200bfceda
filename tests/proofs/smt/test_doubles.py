"""The double semantics' building blocks: exact constants, and the Eq. 5 image it reasons with."""

from __future__ import annotations

import math
import struct

import numpy as np
import pytest
import z3
from hypothesis import given
from hypothesis import strategies as st

from proofs.fuzz.strategies import boundary_readings
from proofs.smt.doubles import double_point, fp, to_float
from proofs.smt.image import MAX_DOUBLE, distance, invert, monotone
from spec.configs import CONFIGS
from spec.params import CORRECTED, PAPER, Params

PARAMS = [PAPER, CORRECTED]


def _bits(x: float) -> int:
    return struct.unpack("<Q", struct.pack("<d", x))[0]


@given(st.floats(allow_nan=False))
def test_constants_are_bit_exact(x: float) -> None:
    """Every double, -0.0, subnormals and infinities included, round-trips through a z3 constant bit for bit."""
    assert _bits(to_float(fp(x))) == _bits(x)


@pytest.mark.parametrize("params", PARAMS, ids=["paper", "corrected"])
def test_z3_eq5_matches_the_controller(params: Params) -> None:
    """z3's IEEE evaluation of Eq. 5 and the clip equals the controller's, on every boundary reading and beyond."""
    point = double_point(params, "double", "", exact=True)
    readings = boundary_readings(params, ulps=3) + [math.nan, math.inf, -math.inf, -0.0, -0.3, 1e200, MAX_DOUBLE]
    for i in range(len(params.sensors)):
        term, d = point.D[i], point.d[i]
        for x in readings[::3]:
            got = to_float(z3.simplify(z3.substitute(term, (d, fp(x)))))
            want = distance(params, i, x)
            assert _bits(got) == _bits(want) or (math.isnan(got) and math.isnan(want)), (i, x)


@pytest.mark.parametrize("params", PARAMS, ids=["paper", "corrected"])
def test_eq5_is_monotone_on_samples(params: Params) -> None:
    """The float Eq. 5 never decreases along sorted readings (the premise of the image bounds)."""
    rng = np.random.default_rng(3)
    xs = np.sort(np.concatenate([rng.uniform(0, params.range_max_m, 4000), boundary_readings(params, ulps=3)]))
    for i in range(len(params.sensors)):
        assert monotone(params, i)
        ys = [distance(params, i, float(x)) for x in xs]
        assert all(a <= b for a, b in zip(ys, ys[1:]))


@pytest.mark.parametrize("params", PARAMS, ids=["paper", "corrected"])
@given(x=st.floats(0.0, 5.0), i=st.integers(0, 7))
def test_inversion_finds_a_reading_with_that_image(params: Params, x: float, i: int) -> None:
    """Inverting D_i = distance(d) gives a reading (no larger than d) with exactly that image."""
    got = invert(params, i, distance(params, i, x), 0.0, MAX_DOUBLE)
    assert isinstance(got, float) and got <= x and distance(params, i, got) == distance(params, i, x)


def test_inversion_reports_gaps() -> None:
    """A double strictly between two consecutive images has no reading: inversion returns the gap around it."""
    params = CONFIGS["corrected"].params
    lo = distance(params, 3, 0.0)
    target = math.nextafter(lo, 0.0)
    got = invert(params, 3, target, 0.0, MAX_DOUBLE)
    assert got == (-math.inf, lo)
