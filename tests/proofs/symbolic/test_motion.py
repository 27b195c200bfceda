"""EQ-12 to EQ-15: phi_0, the circle, the heading on it, and mu, from Eq. 2's kinematics."""

from __future__ import annotations

from collections.abc import Callable

import sympy as sp

from proofs.obligation import Outcome
from proofs.results import Verdict
from proofs.symbolic import motion


def _step(out: Outcome, prefix: str) -> list[str]:
    return [s.verdict.value for s in out.details.steps if s.name.startswith(prefix)]


def test_phi0_depends_on_the_length_unit(outcome: Callable[..., Outcome]) -> None:
    """EQ-12 is refuted: phi_0 is 1.05 rad with v_max in m/s and 0.0174 rad in cm/s."""
    out = outcome("EQ-12")
    assert out.verdict is Verdict.refuted and abs(out.witness["phi0_rad_cm"] - 0.01743) < 1e-4


def test_phi0_is_where_branch_one_reaches_omega_max(outcome: Callable[..., Outcome]) -> None:
    """EQ-12's switching-angle step is proved."""
    assert _step(outcome("EQ-12"), "phi_0 solves") == ["proved"]


def test_phi0_with_the_ratio_inverted_is_not_the_switch() -> None:
    """atan(v_max / omega_max) fails the switching-angle step."""
    out = motion.check_eq12(60.0, printed=lambda w, v: sp.atan(v / w))
    assert _step(out, "phi_0 solves") == ["refuted"]


def test_eq13_is_proved(outcome: Callable[..., Outcome]) -> None:
    """Eq. 13 is the radius of the circle a constant command drives through (x_k, y_k)."""
    assert outcome("EQ-13").verdict is Verdict.proved


def test_eq13_without_the_half_is_refuted() -> None:
    """r = (x_k^2 + y_k^2) / y_k is refuted."""
    assert motion.check_eq13(60.0, printed=lambda x, y: (x**2 + y**2) / y).verdict is Verdict.refuted


def test_eq14_fails_only_on_the_x_axis(outcome: Callable[..., Outcome]) -> None:
    """EQ-14 is refuted at y_k = 0 while every off-axis step (both signs of y_k) is proved."""
    out = outcome("EQ-14")
    off_axis = _step(out, "y_k > 0") + _step(out, "y_k < 0")
    assert out.verdict is Verdict.refuted and set(off_axis) == {"proved"} and out.witness["y_k"] == 0.0


def test_eq14_limit_on_the_axis_is_zero_behind_too(outcome: Callable[..., Outcome]) -> None:
    """Approaching (-1, 0) from either side, Eq. 14 tends to 0, not pi."""
    q = outcome("EQ-14").details.quantities
    assert q["x_axis[0].x_k"] == -1.0 and q["x_axis[0].limit_from_above"] == q["x_axis[0].limit_from_below"] == 0.0


def test_eq14_with_a_wrong_sign_is_refuted_off_the_axis() -> None:
    """atan2(x_k, r + y_k) fails the y_k > 0 steps."""

    def wrong(x: sp.Expr, y: sp.Expr) -> sp.Expr:
        r = (x**2 + y**2) / (2 * y)
        return sp.Piecewise((sp.atan2(x, r + y), y >= 0), (-sp.atan2(x, y - r), True))

    assert "refuted" in _step(motion.check_eq14(60.0, printed=wrong), "y_k > 0")


def test_eq15_is_proved(outcome: Callable[..., Outcome]) -> None:
    """mu is 1 beyond d-bar_min, proportional below, continuous, in [0, 1], non-decreasing."""
    assert outcome("EQ-15").verdict is Verdict.proved


def test_eq15_with_a_halved_slope_is_refuted() -> None:
    """mu = d / (2 d-bar_min) below the threshold is refuted (discontinuous, not the derivation)."""
    out = motion.check_eq15(60.0, printed=lambda d, m: sp.Piecewise((1, d >= m), (d / (2 * m), True)))
    assert out.verdict is Verdict.refuted
