"""ARC-*: navproof's arc law meets the EQ-16 obligations; wrong laws are refuted by the same checks."""

from __future__ import annotations

import math
from collections.abc import Callable

import pytest
import sympy as sp

from proofs.obligation import Outcome
from proofs.results import Verdict
from proofs.symbolic import arc_law
from spec import equations as E
from spec.params import CORRECTED
from spec.rules import Const, Expr, Named, Rebuild
from tests.proofs.symbolic.pipeline_mutants import mutant


@pytest.mark.parametrize("id_", ["ARC-PARTITION", "ARC-BOUNDS", "ARC-DIRECTION", "ARC-CONTINUITY", "ARC-ARC"])
def test_arc_law_obligations_hold_for_corrected(outcome: Callable[..., Outcome], id_: str) -> None:
    """Each ARC obligation is proved at the corrected configuration."""
    assert outcome(id_, "corrected").verdict is Verdict.proved


def _reversed(xk: sp.Expr, yk: sp.Expr, mu: sp.Expr, vmax: sp.Expr, wmax: sp.Expr) -> tuple[sp.Expr, sp.Expr]:
    """The arc law with forward and backward swapped."""
    v, w = E.arc_law(xk, yk, mu, vmax, wmax)
    return -v, -w


def _half_curvature(xk: sp.Expr, yk: sp.Expr, mu: sp.Expr, vmax: sp.Expr, wmax: sp.Expr) -> tuple[sp.Expr, sp.Expr]:
    """The arc law turning at half the circle's curvature."""
    v, w = E.arc_law(xk, yk, mu, vmax, wmax)
    return v, w / 2


def _no_turn_limit(kappa: sp.Expr, sigma: sp.Expr, mu: sp.Expr, vmax: sp.Expr, wmax: sp.Expr) -> tuple[sp.Expr, sp.Expr]:
    """Always full speed, ignoring omega_max."""
    return sigma * mu * vmax, sigma * mu * vmax * kappa


def test_swapping_forward_and_backward_breaks_direction() -> None:
    """Driving away from the point is refuted by ARC-DIRECTION."""
    assert arc_law.check_direction(60.0, law=_reversed).verdict is Verdict.refuted


def test_swapping_forward_and_backward_breaks_the_half_turn() -> None:
    """Driving away from the point is refuted by ARC-ARC (more than half a turn)."""
    assert arc_law.check_arc(60.0, law=_reversed).verdict is Verdict.refuted


def test_half_curvature_misses_the_point() -> None:
    """omega = v kappa / 2 is refuted by ARC-ARC (not on the circle through the point)."""
    assert arc_law.check_arc(60.0, law=_half_curvature).verdict is Verdict.refuted


def test_ignoring_omega_max_breaks_the_bounds() -> None:
    """A full-speed law without the turn limit is refuted by ARC-BOUNDS."""
    pieces = arc_law.pieces(command=_no_turn_limit)
    assert arc_law.check_bounds(60.0, law=pieces).verdict is Verdict.refuted


def test_the_lateral_jump_is_recorded(outcome: Callable[..., Outcome]) -> None:
    """ARC-CONTINUITY records that v changes sign across x_k = 0 at (0, 1)."""
    q = outcome("ARC-CONTINUITY", "corrected").details.quantities
    assert q["jump_at_x_k_0.v_mps"] > 0 > q["jump_at_x_k_0.v_just_behind_mps"]


class _SidewaysTurn(Rebuild):
    """TurnLeft steering straight to the side: (x_k, y_k) = (lookahead cos(pi/2), lookahead)."""

    def named(self, node: Named, expr: Expr) -> Expr:
        sideways = {
            "x_k[TurnLeft]": Const(CORRECTED.lookahead_m * math.cos(math.pi / 2)),
            "y_k[TurnLeft]": Const(CORRECTED.lookahead_m),
        }
        return Named(node.name, sideways.get(node.name, expr))


def test_a_policy_that_steers_sideways_breaks_continuity() -> None:
    """A compiled policy that turns toward bearing pi/2 (x_k = 0) refutes ARC-CONTINUITY."""
    out = arc_law.check_continuity(60.0, params=CORRECTED, program=mutant(_SidewaysTurn()))
    assert out.verdict is Verdict.refuted and "bearing_rad" in out.witness.names()


def _late_switch(kappa: sp.Expr, sigma: sp.Expr, mu: sp.Expr, vmax: sp.Expr, wmax: sp.Expr) -> tuple[sp.Expr, sp.Expr]:
    """The arc command switching to the turn limit at twice kappa_0."""
    v = sp.Piecewise((sigma * mu * vmax, sp.Abs(kappa) * vmax <= 2 * wmax), (sigma * mu * wmax / sp.Abs(kappa), True))
    return v, v * kappa


def test_a_misplaced_regime_switch_breaks_the_partition() -> None:
    """A speed/turn switch at 2 kappa_0 no longer matches the regime intervals: ARC-PARTITION refuted."""
    assert arc_law.check_partition(60.0, command=_late_switch).verdict is Verdict.refuted
