"""EQ-16-*: Eq. 16's sets, bounds, direction, continuity and arc, and wrong variants refuted."""

from __future__ import annotations

from collections.abc import Callable

import sympy as sp

from proofs.obligation import Outcome
from proofs.results import Verdict
from proofs.symbolic import eq16_law
from proofs.symbolic.pieces import k0
from spec import equations as E
from spec.params import PAPER


def _verdicts(out: Outcome, prefix: str) -> set[str]:
    return {s.verdict.value for s in out.details.steps if s.name.startswith(prefix)}


def test_printed_sets_leave_branches_2_and_3_empty(outcome: Callable[..., Outcome]) -> None:
    """As printed, EQ-16-PARTITION is refuted because branches 2 and 3 are empty."""
    out = outcome("EQ-16-PARTITION")
    failed = {s.name for s in out.details.steps if s.verdict is Verdict.refuted}
    assert out.verdict is Verdict.refuted and failed == {
        "as printed: branch 2 set is non-empty",
        "as printed: branch 3 set is non-empty",
    }


def test_sets_read_as_unions_partition_the_headings() -> None:
    """Read as unions, the four sets partition [-pi, pi] for every kappa_0 > 0."""
    assert eq16_law.check_partition(60.0, as_printed=False).verdict is Verdict.proved


def test_overlapping_sets_are_refuted() -> None:
    """A branch 2 of [-pi/2, pi/2] overlaps branch 1 and is refuted by the same check."""

    def overlapping(p0: sp.Expr) -> tuple[sp.Set, sp.Set, sp.Set]:
        a, _, c = E.eq16_sets_union(p0)
        return a, sp.Interval(-sp.pi / 2, sp.pi / 2), c

    assert eq16_law.check_partition(60.0, printed=overlapping).verdict is Verdict.refuted


def test_bounds_hold_on_every_branch(outcome: Callable[..., Outcome]) -> None:
    """|v| <= mu v_max and |omega| <= mu omega_max on all eleven pieces, for every kappa_0 > 0."""
    assert outcome("EQ-16-BOUNDS").verdict is Verdict.proved


def test_printed_reading_breaks_the_bounds(outcome: Callable[..., Outcome]) -> None:
    """The bounds erratum shows |v| far above v_max near phi_d = pi under the printed intersections."""
    w = outcome("EQ-16-BOUNDS").details.erratum.witness
    assert abs(w["v_mps"]) > 10 * PAPER.v_max_mps


def _doubled(phi: sp.Expr, mu: sp.Expr, vmax: sp.Expr, wmax: sp.Expr) -> tuple:
    cmds = list(E.eq16_commands(phi, mu, vmax, wmax))
    cmds[1] = (2 * cmds[1][0], cmds[1][1])
    return tuple(cmds)


def test_a_law_with_doubled_branch_2_speed_breaks_the_bounds() -> None:
    """Doubling branch 2's v is refuted by the bounds check."""
    law = eq16_law.pieces(k0, _doubled)
    assert eq16_law.check_bounds(60.0, law=law, errata=False).verdict is Verdict.refuted


def test_direction_fails_only_on_the_backward_branches(outcome: Callable[..., Outcome]) -> None:
    """EQ-16-DIRECTION is refuted on branches 3 and 4 and proved on branches 1 and 2."""
    out = outcome("EQ-16-DIRECTION")
    assert _verdicts(out, "branch 1") | _verdicts(out, "branch 2") == {"proved"}
    assert "refuted" in _verdicts(out, "branch 3") and "refuted" in _verdicts(out, "branch 4")


def test_direction_holds_when_read_as_a_heading(outcome: Callable[..., Outcome]) -> None:
    """Read as 'omega turns the heading toward phi_d', every direction step is proved."""
    assert {
        c.value
        for c in outcome("EQ-16-DIRECTION").details.quantities
        if c.name.startswith("heading_reading[") and c.name.endswith(".verdict")
    } == {"proved"}


def test_continuity_holds_at_every_boundary(outcome: Callable[..., Outcome]) -> None:
    """(v, omega) is continuous at +-phi_0, +-pi/2, +-(pi - phi_0) and across pi = -pi."""
    assert outcome("EQ-16-CONTINUITY").verdict is Verdict.proved


def test_a_jump_at_phi0_is_refuted() -> None:
    """With branch 2's v doubled, the continuity check finds the jump at phi_0."""
    out = eq16_law.check_continuity(60.0, law=eq16_law.pieces(k0, _doubled), errata=False)
    assert out.verdict is Verdict.refuted and _verdicts(out, "at phi_0") == {"refuted"}


def test_turn_left_point_is_driven_backward(outcome: Callable[..., Outcome]) -> None:
    """EQ-16-ARC's witness is TurnLeft's steering point (1 m at 60 degrees), given v < 0."""
    w = outcome("EQ-16-ARC").witness
    assert (round(w["x_k"], 3), round(w["y_k"], 3)) == (0.5, 0.866) and w["v_mps"] < 0


def test_arc_check_accepts_a_point_on_the_commanded_circle() -> None:
    """At bearing 0.3 rad and distance cos(0.6)/cos(0.3), branch 1 happens to drive the circle."""
    b = sp.Rational(3, 10)
    x, y = sp.cos(2 * b), sp.cos(2 * b) * sp.tan(b)
    assert eq16_law.arc_mismatch(x, y, PAPER) is None


def _mirrored_turn(phi: sp.Expr, mu: sp.Expr, vmax: sp.Expr, wmax: sp.Expr) -> tuple:
    cmds = list(E.eq16_commands(phi, mu, vmax, wmax))
    cmds[0] = (cmds[0][0], -cmds[0][1])
    return tuple(cmds)


def test_a_forward_branch_turning_away_is_refuted() -> None:
    """With branch 1's omega negated, the direction check refutes branch 1."""
    out = eq16_law.check_direction(60.0, law=eq16_law.pieces(k0, _mirrored_turn))
    assert "refuted" in _verdicts(out, "branch 1")
