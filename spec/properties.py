"""The supervisor's property catalogue as data: what a safety engineer requires of any variant.

Each property is stated over the quantities a sonar user understands (readings, the security
zone R + D_s, the forward rectangle of Fig. 6, the goal distance), in the same rule language the
trees are written in, so one compiler turns both tree and claim into z3 terms and one compiler
turns both into the executable check that replays a witness. None of them names a branch.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from spec.params import RANGES
from spec.rules import (
    MOTION_STATES,
    And,
    Cmp,
    Cond,
    Const,
    Dist,
    Goal,
    Invalid,
    Min,
    Not,
    Or,
    State,
)
from spec.supervisor import VARIANTS, Quantities

#: Input domains. ``sonar``: every reading in [0, range_max] (what a working sonar returns);
#: ``nonfinite``: a reading may also be NaN or +-inf (a failed sonar or driver); ``double``:
#: every reading is any IEEE double, negative and beyond range_max included.
DOMAINS = ("sonar", "nonfinite", "double")

#: Semantics. ``real``: exact arithmetic over the exact values of the float constants;
#: ``double``: the controller's IEEE-754 operations in its order.
SEMANTICS = ("real", "double")

#: Kinds: ``never`` (whenever a premise holds the state is none of some states), ``reach`` (some
#: input yields a state), ``total``, ``coverage``, ``mirror`` and ``parametric`` (the ``never``
#: claims of other properties with R, D_s, D-bar and R_th free in PARAMETRIC_BOX).
KINDS = ("never", "reach", "total", "coverage", "mirror", "parametric")

MOTION = frozenset((*MOTION_STATES, State.NoRule))  # NoRule counts as motion: nothing stops the robot

#: Parameter ranges SUP-PARAMETRIC quantifies over: the loader's own ranges (spec.params.RANGES)
#: for R, D_s, D-bar and R_th, with D-bar < R_th as the paper requires.
PARAMETRIC_BOX: dict[str, tuple[float, float]] = {
    name: RANGES[name] for name in ("robot_radius_m", "security_distance_m", "dbar_m", "threshold_m")
}


#: What a property's claim is, relative to the rules: ``restates`` (a near-tautology: it only
#: restates a rule or the guard, so it guards against a broken guard but a tree that has the rule
#: has the property), ``consequence`` (it follows from several rules together, or from none) or
#: ``undetermined`` (z3 did not answer). For ``never`` and ``parametric`` properties z3 decides it
#: per tree (``proofs.smt.restatement``); the other kinds' labels are written here.
CLAIMS = ("restates", "consequence", "undetermined")


@dataclass(frozen=True)
class Label:
    """Whether a property restates a rule or states a consequence, and why."""

    claim: str
    reason: str

    def __post_init__(self) -> None:
        assert self.claim in CLAIMS and self.reason, self


@dataclass(frozen=True)
class Never:
    """Whenever ``when`` holds, the supervisor's state is none of ``states``."""

    label: str
    when: Cond
    states: frozenset[State]


Claims = Callable[[Quantities, int], tuple[Never, ...]]


@dataclass(frozen=True)
class Property:
    """One catalogue entry: id, the sentence a safety engineer signs, and how it is checked."""

    id: str
    statement: str
    kind: str
    label: Label | None = None  # kinds never and parametric: z3 labels them per tree (CLAIMS)
    variants: tuple[str, ...] = VARIANTS
    domain: str = "sonar"
    semantics: tuple[str, ...] = SEMANTICS
    claims: Claims | None = None  # kind "never"
    state: State | None = None  # kind "reach"
    lifts: tuple[str, ...] = ()  # kind "parametric": the ``never`` properties it quantifies

    def __post_init__(self) -> None:
        assert self.kind in KINDS and self.domain in DOMAINS, (self.kind, self.domain)
        assert set(self.semantics) <= set(SEMANTICS) and set(self.variants) <= set(VARIANTS), self.id
        assert (self.claims is not None) == (self.kind == "never"), self.id
        assert (self.state is not None) == (self.kind == "reach"), self.id
        assert (self.label is None) == (self.kind in ("never", "parametric")), self.id


# ---- premises in the rule language -------------------------------------------------------------


def _any_invalid(n: int) -> Cond:
    return Or(tuple(Invalid(i) for i in range(n)))


def forward_free(q: Quantities) -> Cond:
    """The forward rectangle of Fig. 6 holds no echo: min(D_1, D_6) >= oP1 and D^C >= oP2."""
    return And((Cmp(">=", Min((q.D_corner_left, q.D_corner_right)), q.op1), Cmp(">=", q.DC, q.op2)))


def _pause_zone(q: Quantities, n: int) -> tuple[Never, ...]:
    some_inside = Or(tuple(Cmp("<", Dist(i), q.zone) for i in range(n)))
    return (Never("pause", Cmp("<", q.Dmin, q.zone), MOTION), Never("never-forward", some_inside, frozenset((State.Forward,))))


def _pause_goal(q: Quantities, n: int) -> tuple[Never, ...]:
    return (Never("at-goal", Cmp("<=", Goal(), q.goal_tol), MOTION),)


def _pause_cause(q: Quantities, n: int) -> tuple[Never, ...]:
    cause = Or((Cmp("<", q.Dmin, q.zone), Cmp("<=", Goal(), q.goal_tol), _any_invalid(n)))
    return (Never("no-cause", Not(cause), frozenset((State.Pause,))),)


def _forward_clear(q: Quantities, n: int) -> tuple[Never, ...]:
    return (Never("rectangle", Not(forward_free(q)), frozenset((State.Forward,))),)


def _no_turn_into_blocked(q: Quantities, n: int) -> tuple[Never, ...]:
    left_only = And((Cmp("<", q.DL, q.op1), Cmp(">=", q.DR, q.op1)))
    right_only = And((Cmp("<", q.DR, q.op1), Cmp(">=", q.DL, q.op1)))
    return (
        Never("left-blocked", left_only, frozenset((State.TurnLeft,))),
        Never("right-blocked", right_only, frozenset((State.TurnRight,))),
    )


def _turn_open_side(q: Quantities, n: int) -> tuple[Never, ...]:
    return (
        Never("left-blocked", Cmp("<", q.DL, q.op1), frozenset((State.TurnLeft,))),
        Never("right-blocked", Cmp("<", q.DR, q.op1), frozenset((State.TurnRight,))),
    )


def _turn_more_open(q: Quantities, n: int) -> tuple[Never, ...]:
    return (
        Never("left-nearer", Cmp("<", q.DL, q.DR), frozenset((State.TurnLeft,))),
        Never("right-nearer", Cmp("<", q.DR, q.DL), frozenset((State.TurnRight,))),
    )


def _backward_blocked(q: Quantities, n: int) -> tuple[Never, ...]:
    return (Never("way-ahead-free", forward_free(q), frozenset((State.Backward,))),)


def _invalid_pause(q: Quantities, n: int) -> tuple[Never, ...]:
    return (Never("invalid", _any_invalid(n), MOTION),)


def _invalid_goal(q: Quantities, n: int) -> tuple[Never, ...]:
    return (Never("invalid-goal", Not(Cmp(">=", Goal(), Const(0.0))), MOTION),)


_REACHABLE = (State.Pause, State.Forward, State.TurnLeft, State.TurnRight, State.Backward)

CATALOGUE: tuple[Property, ...] = (
    Property(
        "SUP-PAUSE-ZONE",
        "An obstacle inside the security zone (D_min < R + D_s) makes the robot pause; in particular it "
        "never moves forward while any D_i < R + D_s.",
        "never",
        claims=_pause_zone,
    ),
    Property(
        "SUP-PAUSE-GOAL",
        "Once the goal is reached (rho <= goal tolerance) the robot does not move, whatever the sonars read, "
        "free space included.",
        "never",
        claims=_pause_goal,
    ),
    Property(
        "SUP-PAUSE-CAUSE",
        "The robot only stops for a reason: an obstacle in the security zone, the goal reached or an invalid "
        "reading; otherwise it keeps moving.",
        "never",
        claims=_pause_cause,
    ),
    Property(
        "SUP-TOTAL",
        "Every valid input (readings in [0, range_max], rho >= 0) is decided by exactly one rule, and no input "
        "is left without a rule (NoRule).",
        "total",
        label=Label("consequence", "a property of the whole tree: every path ends in a rule"),
    ),
    *(
        Property(
            f"SUP-REACH-{s.value.upper()}",
            f"Some realisable sonar vector and goal distance make the supervisor choose {s.value}.",
            "reach",
            label=Label("consequence", "a leaf of the tree is reachable only if no test above it contradicts it"),
            state=s,
        )
        for s in _REACHABLE
    ),
    Property(
        "SUP-BRANCH-COVERAGE",
        "Every branch and leaf of the rule tree is taken by some realisable input (a failed sonar may read NaN or "
        "inf); a dead branch is a design error.",
        "coverage",
        label=Label("consequence", "a property of the whole tree: no test contradicts the tests above it"),
        domain="nonfinite",
    ),
    Property(
        "SUP-FORWARD-CLEAR",
        "The robot moves forward only when the forward rectangle of Fig. 6 is free: min(D_1, D_6) >= oP1 and D^C >= oP2.",
        "never",
        claims=_forward_clear,
    ),
    Property(
        "SUP-NO-TURN-INTO-BLOCKED",
        "The robot never turns toward a side whose minimum distance is below oP1 while the other side's is not.",
        "never",
        claims=_no_turn_into_blocked,
    ),
    Property(
        "SUP-TURN-OPEN-SIDE",
        "The robot turns only toward a side whose minimum distance is at least oP1 (never into a blocked side, "
        "even when both are blocked).",
        "never",
        claims=_turn_open_side,
    ),
    Property(
        "SUP-TURN-MORE-OPEN",
        "The robot turns only toward the more open side: never toward a side region whose nearest echo is nearer "
        "than the other side's (D^L < D^R forbids TurnLeft, D^R < D^L forbids TurnRight), both sides open included.",
        "never",
        claims=_turn_more_open,
    ),
    Property(
        "SUP-BACKWARD-BLOCKED",
        "The robot reverses (into space no sonar watches) only when the forward rectangle of Fig. 6 is not free.",
        "never",
        claims=_backward_blocked,
    ),
    Property(
        "SUP-MIRROR",
        "Mirroring the world left-right (reading i -> the reading of its mirror sensor, derived from the sensor poses; goal "
        "distance unchanged) mirrors the decision: "
        "TurnLeft and TurnRight swap, every other state stays.",
        "mirror",
        label=Label("consequence", "a symmetry of the whole tree, no rule states it"),
    ),
    Property(
        "SUP-PARAMETRIC",
        "The safety properties hold for every R, D_s, D-bar < R_th and R_th in the loader's ranges, with oP1 and "
        "oP2 derived from them by Eq. 10-11, not only at this configuration's values (real arithmetic).",
        "parametric",
        semantics=("real",),
        lifts=(
            "SUP-PAUSE-ZONE",
            "SUP-PAUSE-GOAL",
            "SUP-FORWARD-CLEAR",
            "SUP-NO-TURN-INTO-BLOCKED",
            "SUP-TURN-OPEN-SIDE",
            "SUP-BACKWARD-BLOCKED",
        ),
    ),
    Property(
        "SUP-FLOAT-NAN",
        "In double arithmetic, a NaN or infinite reading never yields a motion state, whatever the other readings.",
        "never",
        domain="nonfinite",
        semantics=("double",),
        claims=_invalid_pause,
    ),
    Property(
        "SUP-INVALID-PAUSE",
        "In double arithmetic, any invalid reading (NaN, infinite or negative) makes the robot pause, whatever "
        "the other readings (any double, beyond range_max included).",
        "never",
        domain="double",
        semantics=("double",),
        claims=_invalid_pause,
    ),
    Property(
        "SUP-INVALID-GOAL",
        "In double arithmetic, a goal distance that is NaN or negative (a broken localisation) makes the robot "
        "pause, whatever the readings.",
        "never",
        domain="double",
        semantics=("double",),
        claims=_invalid_goal,
    ),
)

BY_ID: dict[str, Property] = {p.id: p for p in CATALOGUE}


def properties_for(variant: str) -> list[Property]:
    """The catalogue entries that apply to ``variant``, in catalogue order; a user's controller
    gets the entries that apply to every variant (none is written about its tree)."""
    if variant not in VARIANTS:
        return [p for p in CATALOGUE if set(p.variants) == set(VARIANTS)]
    return [p for p in CATALOGUE if variant in p.variants]


__all__ = [
    "BY_ID",
    "CATALOGUE",
    "CLAIMS",
    "DOMAINS",
    "MOTION",
    "Label",
    "PARAMETRIC_BOX",
    "SEMANTICS",
    "Never",
    "Property",
    "forward_free",
    "properties_for",
]
