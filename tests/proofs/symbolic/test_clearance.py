"""GEOM-FOOTPRINT and STEP-CLEARANCE at each configuration, and the step bound's soundness."""

from __future__ import annotations

import math
from collections.abc import Callable

import pytest
import sympy as sp
from hypothesis import given
from hypothesis import strategies as st

from proofs.obligation import Outcome
from proofs.results import Verdict
from proofs.symbolic import clearance
from proofs.symbolic.decide import exact
from spec.params import PAPER


def test_paper_radius_does_not_hold_the_footprint(outcome: Callable[..., Outcome]) -> None:
    """At the paper's R = 0.22 m the corner (0.22, 0.19) lies 0.2907 m out: GEOM-FOOTPRINT refuted."""
    out = outcome("GEOM-FOOTPRINT", "printed")
    assert out.verdict is Verdict.refuted and abs(out.witness["corner_distance_m"] - 0.29069) < 1e-5


def test_corrected_radius_holds_the_footprint(outcome: Callable[..., Outcome]) -> None:
    """At the corrected R = 0.30 m, GEOM-FOOTPRINT is proved."""
    assert outcome("GEOM-FOOTPRINT", "corrected").verdict is Verdict.proved


@pytest.mark.parametrize("variant", ["printed", "prose", "corrected"])
def test_one_period_is_clear(outcome: Callable[..., Outcome], variant: str) -> None:
    """STEP-CLEARANCE is proved at every configuration's parameters."""
    assert outcome("STEP-CLEARANCE", variant).verdict is Verdict.proved


def test_the_faster_reading_of_v_max_is_refuted() -> None:
    """At v_max = 0.523 m/s (the OCR line's other reading) a corner reaches beyond R + D_s."""
    out = clearance.check_step(60.0, params=PAPER.replace(v_max_mps=0.523))
    assert out.verdict is Verdict.refuted and out.witness["reach_m"] > out.witness["zone_m"]


def test_v_max_limit_is_where_the_bound_meets_the_zone(outcome: Callable[..., Outcome]) -> None:
    """The reported largest v_max puts the reach bound exactly on R + D_s."""
    details = outcome("STEP-CLEARANCE", "printed").details.quantities
    bound = clearance.reach_bound_sq(PAPER, sp.Float(details["v_max_limit_mps"], 30))
    assert math.isclose(math.sqrt(float(bound)), details["zone_m"], rel_tol=1e-9)


@given(corner=st.sampled_from(clearance.corners(PAPER)), s=st.floats(-1.0, 1.0), f=st.floats(-1.0, 1.0))
def test_the_reach_bound_covers_every_motion(corner: tuple, s: float, f: float) -> None:
    """Every corner, every command within the limits: |p|^2 never exceeds the reach bound."""
    T = exact(PAPER.period_s)
    S, Phi = exact(PAPER.v_max_mps) * T, exact(PAPER.omega_max_radps) * T
    phi = sp.Rational(f) * Phi or Phi / 10**6  # the closed form needs phi != 0; the bound is continuous there
    d2 = clearance.swept_distance_sq(corner[0], corner[1], sp.Rational(s) * S, phi)
    assert float(d2) <= float(clearance.reach_bound_sq(PAPER)) + 1e-15


def test_swept_distance_matches_the_path_of_eq2() -> None:
    """The closed form equals |centre + rotated corner| along Eq. 2's path at one sample command."""
    a, h, v, w, t = 0.22, 0.19, 0.3, -0.523, 0.1
    cx, cy, th = v / w * math.sin(w * t), v / w * (1 - math.cos(w * t)), w * t
    px, py = cx + math.cos(th) * a - math.sin(th) * h, cy + math.sin(th) * a + math.cos(th) * h
    assert math.isclose(float(clearance.swept_distance_sq(a, h, v * t, w * t)), px * px + py * py, rel_tol=1e-12)


def test_corrected_meets_the_omega_free_condition(outcome: Callable[..., Outcome]) -> None:
    """At corrected's parameters even the omega-free disc condition rho + v_max T < R + D_s holds."""
    assert outcome("STEP-CLEARANCE", "corrected").details.quantities["disc_condition.holds"] is True
