"""The paper's if-then supervisor (Section 3.1) as three rule trees: printed, prose, corrected.

Every tree is wrapped in the same fail-safe guard (any invalid raw reading -> Pause) before it is
compiled, so the guard is part of what z3 proves and what the controller runs.
"""

from __future__ import annotations

from dataclasses import dataclass

from spec.params import Params
from spec.regions import Regions, regions
from spec.rules import (
    Add,
    And,
    Branch,
    Cmp,
    Dist,
    Goal,
    Invalid,
    Leaf,
    Min,
    Named,
    Not,
    Or,
    Param,
    State,
    Sub,
    Tree,
    ge,
    gt,
    lt,
)
from spec.substitution import replacement

VARIANTS = ("printed", "prose", "corrected")

PAUSE = Leaf(State.Pause)
FORWARD = Leaf(State.Forward)
LEFT = Leaf(State.TurnLeft)
RIGHT = Leaf(State.TurnRight)
BACK = Leaf(State.Backward)
NORULE = Leaf(State.NoRule)


@dataclass(frozen=True)
class Quantities:
    """The named quantities of Eq. 9 and the parameters the rules compare them with."""

    DL: Named
    DC: Named
    DR: Named
    Dmin: Named
    D_corner_left: Dist
    D_corner_right: Dist
    zone: Add
    op1: Param
    op2: Param
    dbar: Param
    goal_tol: Param


def quantities(reg: Regions) -> Quantities:
    """Eq. 9's DL, DC, DR, Dmin as named min-expressions over the derived index sets."""

    def named_min(name: str, idx: tuple[int, ...]) -> Named:
        return Named(name, Min(tuple(Dist(i) for i in idx)))

    return Quantities(
        DL=named_min("DL", reg.left),
        DC=named_min("DC", reg.centre),
        DR=named_min("DR", reg.right),
        Dmin=named_min("Dmin", reg.all),
        D_corner_left=Dist(reg.corner_pair[0]),
        D_corner_right=Dist(reg.corner_pair[1]),
        zone=Add(Param("robot_radius_m"), Param("security_distance_m")),
        op1=Param("op1_m"),
        op2=Param("op2_m"),
        dbar=Param("dbar_m"),
        goal_tol=Param("goal_tol_m"),
    )


def _pause_condition(q: Quantities) -> Or:
    """(D_min < R + D_s) || (rho ~ 0), the first line of the pseudocode.

    "rho ~ 0" is written !(rho > rho_tol): the same as rho <= rho_tol for every real rho, and a
    NaN goal distance (a broken localisation) then pauses instead of driving on.
    """
    return Or((lt(q.Dmin, q.zone), Not(gt(Goal(), q.goal_tol))))


def _corners_clear(q: Quantities) -> Cmp:
    return ge(Min((q.D_corner_left, q.D_corner_right)), q.op1)


def _option1_printed(q: Quantities) -> Tree:
    """Option 1 as printed: turn only when both sides are wider than oP2."""
    return Branch(
        gt(Min((q.DL, q.DR)), q.op2),
        Branch(
            And((lt(q.DL, q.DR), lt(q.DC, Sub(q.DR, q.dbar)))),
            RIGHT,
            Branch(And((gt(q.DL, q.DR), lt(q.DC, Sub(q.DL, q.dbar)))), LEFT, FORWARD),
        ),
        FORWARD,
    )


def printed_tree(q: Quantities) -> Tree:
    """The pseudocode of Section 3.1 as printed, repairing only unambiguous OCR damage.

    Reading decisions: the OCR's "(x) " is &&; the repeated "else state = TurnLeft;" lines and
    stray braces are OCR duplication of one else; "If min(D^L < D^R) (x) (D^C < D^R - Dbar))" is
    two printed lines run together: "If (min(D^L, D^R) > oP2) {" (the prose's Option 1 test) and
    "If ((D^L < D^R) && (D^C < D^R - Dbar))"; "(D^L < O^R - Dbar)" is D^L < D^R - Dbar. What is
    printed is kept where it looks wrong: Option 2 turns left on every tie, and both Option 3
    branches print TurnLeft, the first while the left side is the blocked one.
    """
    return Branch(
        _pause_condition(q),
        PAUSE,
        Branch(
            _corners_clear(q),
            Branch(ge(q.DC, q.op2), _option1_printed(q), Branch(lt(q.DL, Sub(q.DR, q.dbar)), RIGHT, LEFT)),  # Option 2
            Branch(
                And((lt(q.DL, q.op1), gt(q.DR, q.op1))),
                LEFT,  # Option 3
                Branch(And((gt(q.DL, q.op1), lt(q.DR, q.op1))), LEFT, BACK),
            ),
        ),
    )


def prose_tree(q: Quantities) -> Tree:
    """The rules as the prose of Options 1-3 states them; NoRule where the prose gives none.

    Option 1: min(D^L, D^R) <= oP2 -> Forward; otherwise D^L > D^R && D^C < D^L - Dbar -> TurnLeft,
    D^L < D^R && D^C < Dbar -> TurnRight (the prose prints Dbar, not D^R - Dbar), else Forward.
    Option 2 (D^C < oP2): D^L < D^R - Dbar -> TurnRight, D^R < D^L - Dbar -> TurnLeft; the prose
    says nothing when |D^L - D^R| <= Dbar: NoRule. Option 3 (min(D_1, D_6) < oP1): D^R < oP1 &&
    D^L > oP1 -> TurnLeft, D^R > oP1 && D^L < oP1 -> TurnRight, otherwise Backward.
    """
    option1 = Branch(
        gt(Min((q.DL, q.DR)), q.op2),
        Branch(
            And((gt(q.DL, q.DR), lt(q.DC, Sub(q.DL, q.dbar)))),
            LEFT,
            Branch(And((lt(q.DL, q.DR), lt(q.DC, q.dbar))), RIGHT, FORWARD),
        ),
        FORWARD,
    )
    option2 = Branch(lt(q.DL, Sub(q.DR, q.dbar)), RIGHT, Branch(lt(q.DR, Sub(q.DL, q.dbar)), LEFT, NORULE))
    option3 = Branch(And((lt(q.DR, q.op1), gt(q.DL, q.op1))), LEFT, Branch(And((gt(q.DR, q.op1), lt(q.DL, q.op1))), RIGHT, BACK))
    return Branch(_pause_condition(q), PAUSE, Branch(_corners_clear(q), Branch(ge(q.DC, q.op2), option1, option2), option3))


def corrected_tree(q: Quantities) -> Tree:
    """navproof's variant: total, deterministic, mirror-symmetric, never turns into a blocked side.

    Forward only when the rectangle of Fig. 6 is free (min(D_1, D_6) >= oP1 and D^C >= oP2), with
    Option 1's turn preference written symmetrically (D^R - Dbar for the right turn, as printed).
    Otherwise a side is open when its minimum is at least oP1: turn to the only open side, to the
    wider of two open sides, and back up when no side is open or the two are exactly equal (an
    exact tie has no symmetric choice of side).
    """
    left_open, right_open = ge(q.DL, q.op1), ge(q.DR, q.op1)
    forward_free = And((_corners_clear(q), ge(q.DC, q.op2)))
    option1 = Branch(
        gt(Min((q.DL, q.DR)), q.op2),
        Branch(
            And((gt(q.DR, q.DL), lt(q.DC, Sub(q.DR, q.dbar)))),
            RIGHT,
            Branch(And((gt(q.DL, q.DR), lt(q.DC, Sub(q.DL, q.dbar)))), LEFT, FORWARD),
        ),
        FORWARD,
    )
    blocked = Branch(
        And((left_open, right_open)),
        Branch(gt(q.DR, q.DL), RIGHT, Branch(gt(q.DL, q.DR), LEFT, BACK)),
        Branch(left_open, LEFT, Branch(right_open, RIGHT, BACK)),
    )
    return Branch(_pause_condition(q), PAUSE, Branch(forward_free, option1, blocked))


_BUILDERS = {"printed": printed_tree, "prose": prose_tree, "corrected": corrected_tree}


def guard(tree: Tree, n_sensors: int) -> Tree:
    """The fail-safe wrapper: any invalid raw reading -> Pause, else ``tree``."""
    return Branch(Or(tuple(Invalid(i) for i in range(n_sensors))), PAUSE, tree)


def variant_tree(variant: str, params: Params) -> Tree:
    """The unguarded rule tree of ``variant`` for the sensor array of ``params``."""
    if variant not in _BUILDERS:
        from spec.errors import InputError

        raise InputError(f"variant={variant!r}: expected one of {', '.join(VARIANTS)}")
    return _BUILDERS[variant](quantities(regions(params)))


def written_tree(variant: str, params: Params) -> Tree:
    """The guarded tree as written here, ignoring any substitution: guard(variant_tree)."""
    return guard(variant_tree(variant, params), len(params.sensors))


def supervisor_tree(variant: str, params: Params) -> Tree:
    """The guarded tree that every backend compiles: the substituted pipeline's tree while a
    substitution for ``variant`` is in force (``spec.substitution``), else ``written_tree``."""
    if replacement(variant) is None:
        return written_tree(variant, params)
    from spec.pipeline import pipeline

    return pipeline(variant, params).tree


__all__ = ["VARIANTS", "Quantities", "guard", "quantities", "supervisor_tree", "variant_tree", "written_tree"]
