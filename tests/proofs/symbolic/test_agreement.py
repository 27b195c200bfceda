"""IMPL-*: nav_impl agrees with the sympy equations on 1,000+ points; wrong implementations do not."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pytest
import sympy as sp

from nav_impl import geometry as G
from nav_impl import velocity as NV
from proofs.obligation import Outcome
from proofs.records import SymbolicDetails
from proofs.results import Verdict
from proofs.symbolic import agreement
from spec import equations as E
from spec.params import CORRECTED, PAPER

CASES = list(agreement.CHECKS)


@pytest.mark.parametrize("params", [PAPER, CORRECTED], ids=["paper", "corrected"])
@pytest.mark.parametrize("id_", CASES)
def test_implementation_agrees_with_the_equation(id_: str, params: object) -> None:
    """The nav_impl function agrees with its sympy form at every sampled point: not refuted, never proved."""
    with np.errstate(all="ignore"):
        assert agreement.CHECKS[id_][1](60.0, params=params).verdict is Verdict.not_refuted


@pytest.mark.parametrize("id_", CASES)
def test_agreement_records_its_sample(id_: str, outcome: Callable[..., Outcome]) -> None:
    """Each IMPL-* outcome records at least 1,000 sampled points and the span of every input it sampled."""
    out = outcome(id_)
    assert isinstance(out.details, SymbolicDetails) and out.details.sampling is not None
    assert out.details.sampling.points >= agreement.MIN_POINTS and out.details.sampling.domain
    assert all(s.low <= s.high for s in out.details.sampling.domain if s.low == s.low)


def test_checks_cover_a_thousand_points(outcome: Callable[..., Outcome]) -> None:
    """Every agreement step compares at least 1,000 points."""
    steps = [s.name for s in outcome("IMPL-EQ-3").details.steps]
    assert all(int(s.split(" on ")[-1].split()[0]) >= agreement.MIN_POINTS for s in steps if " on " in s)


def test_too_few_points_decide_nothing() -> None:
    """A comparison on fewer than 1,000 points is unknown, even when the values agree."""
    x = np.arange(10.0)
    assert agreement.compare("tiny", {"x": x}, x, x).step[1] is Verdict.unknown


def test_scaled_distance_is_refuted() -> None:
    """center_distance off by one part in a million is refuted, with the point and both values."""
    out = agreement.check_eq5(60.0, params=PAPER, impl=lambda d, p: G.center_distance(d, p) * (1 + 1e-6))
    assert out.verdict is Verdict.refuted and {"d", "impl_0", "spec_0"} <= set(out.witness.names())


def test_swapped_sonar_axes_are_refuted() -> None:
    """sonar_points_body with cos and sin swapped is refuted."""

    def swapped(d: np.ndarray, p: object) -> tuple[np.ndarray, np.ndarray]:
        x, y = G.sonar_points_body(d, p)
        return y, x

    assert agreement.check_eq3(60.0, params=PAPER, impl=swapped).verdict is Verdict.refuted


def test_printed_intersections_as_an_implementation_are_refuted() -> None:
    """Eq. 16 implemented with its printed intersections disagrees with the union reading."""
    v, w = E.eq16(E.phi, E.mu, E.v_max, E.omega_max)
    f = sp.lambdify((E.phi, E.mu, E.v_max, E.omega_max), (v, w), "numpy")

    def printed(phi: np.ndarray, mu: np.ndarray, p: object) -> tuple:
        with np.errstate(all="ignore"):
            return f(phi, mu, PAPER.v_max_mps, PAPER.omega_max_radps)

    with np.errstate(all="ignore"):
        out = agreement.check_eq16(60.0, params=PAPER, impl=printed, impl_law=NV.law_eq16)
    assert out.verdict is Verdict.refuted


def test_speed_factor_with_a_doubled_threshold_is_refuted() -> None:
    """mu computed against 2 d-bar_min is refuted."""
    out = agreement.check_eq15(60.0, params=PAPER, impl=lambda d, p: NV.speed_factor(d, p.replace(dmin_bar_m=8.0)))
    assert out.verdict is Verdict.refuted
