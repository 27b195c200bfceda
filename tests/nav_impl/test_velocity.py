"""Velocity laws respect their bounds; the arc law drives the circle through its point; the
generated laws agree with the numpy form and the hand-written reference."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

from nav_impl.controller import compiled_pipeline
from proofs.fuzz.strategies import random_batch
from spec.params import CORRECTED, PAPER, Params
from spec.pipeline import LAWS, STEERING
from spec.supervisor import VARIANTS
from tests.nav_impl.reference import POLICIES, arc_heading, eq16, law_arc, law_eq16, speed_factor

coord = st.floats(-5, 5, allow_nan=False)
dist = st.floats(0.0, 10.0)


@given(x=coord, y=coord, d=dist)
def test_arc_law_within_bounds(x: float, y: float, d: float) -> None:
    """|v| <= v_max and |omega| <= omega_max for every point and obstacle distance."""
    v, w = law_arc(x, y, d, CORRECTED)
    assert abs(float(v)) <= CORRECTED.v_max_mps * (1 + 1e-12)
    assert abs(float(w)) <= CORRECTED.omega_max_radps * (1 + 1e-12)


@given(x=coord, y=coord, d=st.floats(0.1, 10.0))
def test_arc_law_passes_through_its_point(x: float, y: float, d: float) -> None:
    """Integrating the commanded (v, omega) exactly reaches (x_k, y_k) for some travel time."""
    assume(math.hypot(x, y) > 1e-3)
    v, w = (float(a) for a in law_arc(x, y, d, CORRECTED))
    assert v != 0.0
    kappa = w / v
    if abs(kappa) < 1e-12:
        assert abs(y) < 1e-9
        return
    r = 1 / kappa  # circle centred at (0, r) through the origin, tangent to the x-axis
    assert math.isclose(x * x + (y - r) ** 2, r * r, rel_tol=1e-9, abs_tol=1e-9)


@given(phi=st.floats(-math.pi, math.pi), d=dist)
def test_eq16_within_bounds(phi: float, d: float) -> None:
    """Eq. 16 as printed keeps |v| <= v_max and |omega| <= omega_max on every branch."""
    v, w = eq16(phi, speed_factor(d, PAPER), PAPER)
    assert abs(float(v)) <= PAPER.v_max_mps * (1 + 1e-9)
    assert abs(float(w)) <= PAPER.omega_max_radps * (1 + 1e-9)


@given(d1=dist, d2=dist)
def test_speed_factor_is_monotone_and_bounded(d1: float, d2: float) -> None:
    """mu lies in [0, 1] and never decreases with obstacle distance."""
    m1, m2 = float(speed_factor(d1, PAPER)), float(speed_factor(d2, PAPER))
    assert 0.0 <= m1 <= 1.0 and (m1 <= m2 if d1 <= d2 else m1 >= m2)


def test_heading_on_the_axis() -> None:
    """Eq. 14's degenerate cases: straight ahead is 0, straight behind is pi."""
    assert float(arc_heading(2.0, 0.0)) == 0.0 and float(arc_heading(-2.0, 0.0)) == math.pi


def test_eq16_laws_are_batched() -> None:
    """Both laws accept arrays and return arrays of the same shape."""
    x = np.linspace(-1, 1, 7)
    for law in (law_eq16, law_arc):
        v, w = law(x, x[::-1], np.full(7, 1.0), PAPER)
        assert np.shape(v) == (7,) and np.shape(w) == (7,)


# ---- the generated laws (spec.pipeline compiled) against the hand-written reference --------------

#: Largest difference in ulps between a command of the scalar form (``math``) and of the numpy form
#: or the reference (numpy's atan2/tan, possibly SIMD kernels on this CPU), at PAPER and CORRECTED.
#: Measured: 0 for v and for every arc-law command (its only libm calls, cos/sin of the Forward
#: bearing, agreed), at most 5 for omega under Eq. 16: omega = mu v_max tan(phi_d) with
#: |phi_d| <= phi_0 ~ 1.05 rad, where a 1-ulp atan2 difference in phi_d becomes ~2.5 ulps of tan.
OMEGA_ULPS = 8


def _ulps(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Distance in units in the last place (0 when equal or both NaN)."""

    def ordered(x: np.ndarray) -> np.ndarray:
        i = np.asarray(x, dtype=float).view(np.int64)
        return np.where(i < 0, np.int64(-(2**63)) - i, i)

    same = (a == b) | (np.isnan(a) & np.isnan(b))
    return np.where(same, 0, np.abs(ordered(a) - ordered(b)))


def _inputs(params: Params, size: int, seed: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Raw readings (40% on or an ulp around a threshold), rho (none, random, at rho_tol) and xi
    (random, and on and an ulp around the clamp of the centre sector)."""
    rng = np.random.default_rng(seed)
    d = random_batch(params, size, seed)
    rho = np.where(rng.random(size) < 0.5, rng.uniform(0.0, 3.0, size), np.inf)
    rho[::13] = params.goal_tol_m
    half = params.sector_width_rad / 2
    edges = [half, -half, np.nextafter(half, 0.0), np.nextafter(half, 4.0), 0.0, -0.0, math.pi, -math.pi]
    xi = rng.uniform(-math.pi, math.pi, size)
    xi[: len(edges)] = edges
    return d, rho, xi


LAW_CASES = [(law, pol, v, p) for law in LAWS for pol in STEERING for v in VARIANTS for p in (PAPER, CORRECTED)]
LAW_IDS = [f"{law}-{pol}-{v}-{'paper' if p is PAPER else 'corrected'}" for law, pol, v, p in LAW_CASES]


@pytest.mark.parametrize(("law", "pol", "variant", "params"), LAW_CASES, ids=LAW_IDS)
def test_generated_commands_match_numpy_and_the_reference(law: str, pol: str, variant: str, params: Params) -> None:
    """On 300 inputs the scalar command equals the numpy form's and the hand-written law's: v bit for
    bit, omega within OMEGA_ULPS (exactly for the arc law)."""
    c = compiled_pipeline(variant, params, law, pol)
    d, rho, xi = _inputs(params, 300, seed=3)
    batch = c.batch(d, rho, xi)
    runs = [c.run(row.tolist(), float(r), float(x)) for row, r, x in zip(d, rho, xi)]
    v, w = np.array([r.v_mps for r in runs]), np.array([r.omega_radps for r in runs])
    ref = [
        POLICIES[pol].command(c.tree.leaf_states[r.leaf], float(x), float(g), r.reported[-1], params, law)
        for r, g, x in zip(runs, rho, xi)
    ]
    ref_v, ref_w = np.array([a for a, _ in ref]), np.array([b for _, b in ref])
    bound = OMEGA_ULPS if law == "eq16" else 0
    assert _ulps(v, batch.v_mps).max() == 0 and _ulps(v, ref_v).max() == 0
    assert _ulps(w, batch.omega_radps).max() <= bound and _ulps(w, ref_w).max() <= bound
