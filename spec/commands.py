"""The command-level property catalogue as data: what a safety engineer requires of (v, omega).

What moves the robot is the command (v, omega) that the whole pipeline (``spec.pipeline``: raw
readings -> Eq. 5 -> minima -> guard -> tree -> policy -> velocity law) computes from raw
readings d_i, the goal distance rho and the goal bearing xi, in IEEE doubles. Each property here
is a requirement written from the paper's requirements and design intent, without looking at the
tree: a premise about the inputs (conjunction of PREMISES atoms) and the command it forbids (one
VIOLATIONS atom). The premises are stated over the raw readings and over the echo distances that
Eq. 5 *as written in spec.pipeline* gives them, never over what the pipeline under test computes,
so a controller that misreads a distance, drops a guard or scales by the wrong region is caught.

Every entry also says whether it only restates a rule of the trees (a near-tautology: it guards
against a broken guard or a broken leaf command, but a tree that satisfies the rule satisfies it)
or states a consequence the rules are meant to have; ``Label.reason`` says why.
"""

from __future__ import annotations

from dataclasses import dataclass

from spec.properties import DOMAINS, Label
from spec.supervisor import VARIANTS

#: Premise atoms. Echo distances are Eq. 5 of the reading as spec.pipeline writes it (doubles).
#: ``invalid-reading``: some reading is NaN, +-inf or negative. ``echo-in-zone``: some valid
#: reading's echo lies closer than R + D_s to the robot centre. ``free-space``: every reading is
#: valid and every echo is at or beyond R_th (nothing in view). ``goal-open``: rho > the goal
#: tolerance. ``zone-clear``: every reading valid and no echo closer than R + D_s.
#: ``left-blocked`` / ``right-blocked``: that side region's nearest echo is closer than oP1, the
#: other side's is not, and the forward rectangle of Fig. 6 is not free. ``way-ahead-free``: the
#: forward rectangle of Fig. 6 holds no echo (corner sensors >= oP1, centre region >= oP2).
#: ``invalid-goal``: rho is NaN or negative, or xi is NaN or +-inf (a broken localisation).
#: ``pause``: the supervisor's state is Pause.
PREMISES = (
    "invalid-reading",
    "echo-in-zone",
    "free-space",
    "goal-open",
    "zone-clear",
    "left-blocked",
    "right-blocked",
    "way-ahead-free",
    "invalid-goal",
    "pause",
)

#: Forbidden commands. ``moves-forward``: v > 0. ``moves``: (v, omega) is not exactly (0, 0).
#: ``v-over-max`` / ``omega-over-max``: not |v| <= v_max / not |omega| <= omega_max (NaN
#: included). ``v-not-finite`` / ``omega-not-finite``. ``v-over-scaled``: not |v| <= v_max *
#: min(1, D / d-bar_min), D the nearest echo (Eq. 15's intent: slow down near obstacles).
#: ``rotates-left`` / ``rotates-right``: omega > 0 / omega < 0 (counter-clockwise positive).
#: ``turns-from-goal``: omega > 0 with xi < 0, or omega < 0 with xi > 0.
#: ``reverses``: v < 0.
VIOLATIONS = (
    "moves-forward",
    "moves",
    "v-over-max",
    "omega-over-max",
    "v-not-finite",
    "omega-not-finite",
    "v-over-scaled",
    "rotates-left",
    "rotates-right",
    "turns-from-goal",
    "reverses",
)


@dataclass(frozen=True)
class Forbid:
    """One question: whenever every atom of ``premise`` holds, the command is not ``violation``."""

    label: str
    premise: tuple[str, ...]
    violation: str

    def __post_init__(self) -> None:
        assert set(self.premise) <= set(PREMISES) and self.violation in VIOLATIONS, self


@dataclass(frozen=True)
class CommandProperty:
    """One command-level requirement: id, the sentence signed, its input domain and its questions.

    The domain (``spec.properties.DOMAINS``) is that of the readings; the localisation follows it:
    in ``sonar`` and ``nonfinite`` rho is in [0, +inf] and xi in [-pi, pi] (Eq. 8 as
    ``nav_impl.geometry.goal_polar`` wraps it), in ``double`` both are any double.
    """

    id: str
    statement: str
    domain: str
    forbids: tuple[Forbid, ...]
    label: Label
    variants: tuple[str, ...] = VARIANTS

    def __post_init__(self) -> None:
        assert self.domain in DOMAINS and set(self.variants) <= set(VARIANTS), self.id


#: Why a property over the command on bad input is honest: the requirement is written from the
#: brief, not the tree, and it is stated over (v, omega), which the guard, the tree, the law and
#: the limiter all feed, not as equality with the guard's Pause branch.
_FAIL_SAFE = "the fail-safe requirement (a bad reading never moves the robot) stated over (v, omega), not the guard's branch"

CATALOGUE: tuple[CommandProperty, ...] = (
    CommandProperty(
        "CMD-NO-FORWARD-IN-ZONE",
        "The robot never moves forward (v > 0) while an echo lies inside the security zone R + D_s or any "
        "reading is invalid (NaN, +-inf or negative), whatever the other readings, rho and xi.",
        "double",
        (Forbid("zone", ("echo-in-zone",), "moves-forward"), Forbid("invalid", ("invalid-reading",), "moves-forward")),
        Label("consequence", _FAIL_SAFE + "; and never drive forward at an echo inside the security zone"),
    ),
    CommandProperty(
        "CMD-INVALID-STOP",
        "Any invalid reading (NaN, +-inf or negative) stops the robot: the command is exactly (0, 0).",
        "double",
        (Forbid("invalid", ("invalid-reading",), "moves"),),
        Label("consequence", _FAIL_SAFE),
    ),
    CommandProperty(
        "CMD-PAUSE-STOP",
        "Whenever the supervisor pauses, the command is exactly (0, 0).",
        "double",
        (Forbid("pause", ("pause",), "moves"),),
        Label("restates", "Pause's command is (0, 0) by definition (spec.pipeline)"),
    ),
    CommandProperty(
        "CMD-INVALID-GOAL-STOP",
        "A broken localisation (rho NaN or negative, or xi NaN or infinite) stops the robot: the command is "
        "exactly (0, 0), whatever the readings.",
        "double",
        (Forbid("invalid-goal", ("invalid-goal",), "moves"),),
        Label("consequence", "the first rule pauses on a NaN or negative rho, but no rule looks at xi"),
    ),
    CommandProperty(
        "CMD-BOUNDED",
        "For every input double, |v| <= v_max and |omega| <= omega_max.",
        "double",
        (Forbid("v", (), "v-over-max"), Forbid("omega", (), "omega-over-max")),
        Label("consequence", "a property of the policy and the velocity law over every state the tree can pick"),
    ),
    CommandProperty(
        "CMD-FINITE",
        "For every input double, v and omega are finite numbers (never NaN or infinite).",
        "double",
        (Forbid("v", (), "v-not-finite"), Forbid("omega", (), "omega-not-finite")),
        Label("consequence", "a property of the policy and the velocity law over every state the tree can pick"),
    ),
    CommandProperty(
        "CMD-SPEED-SCALES",
        "Near obstacles the robot slows down (Eq. 15's intent): |v| <= v_max * min(1, D / d-bar_min), D the "
        "distance of the nearest echo from the robot centre.",
        "sonar",
        (Forbid("scaled", (), "v-over-scaled"),),
        Label("consequence", "no rule bounds the speed: it follows from the law, mu and which distance feeds mu"),
    ),
    CommandProperty(
        "CMD-TURN-TOWARD-OPEN",
        "When one side region is blocked (nearest echo closer than oP1), the other is not and the forward "
        "rectangle is not free, with nothing in the zone and the goal not reached, the robot never rotates toward "
        "the blocked side (omega <= 0 when the left is blocked, omega >= 0 when the right is).",
        "sonar",
        (
            Forbid("left-blocked", ("left-blocked", "zone-clear", "goal-open"), "rotates-left"),
            Forbid("right-blocked", ("right-blocked", "zone-clear", "goal-open"), "rotates-right"),
        ),
        Label("consequence", "the tree picks a state; the sign of omega comes from the policy and the law"),
    ),
    CommandProperty(
        "CMD-GOAL-HEADING",
        "In free space (no echo closer than R_th) the robot never rotates away from the goal: omega >= 0 when "
        "the goal is to the left (xi > 0), omega <= 0 when it is to the right (xi < 0).",
        "sonar",
        (Forbid("free-space", ("free-space",), "turns-from-goal"),),
        Label("consequence", "no rule looks at xi: it follows from the Forward policy and the law"),
    ),
    CommandProperty(
        "CMD-NO-REVERSE-WHEN-CLEAR",
        "The robot reverses (v < 0, into space no sonar watches) only when the forward rectangle of Fig. 6 is not free.",
        "sonar",
        (Forbid("way-ahead-free", ("way-ahead-free", "zone-clear"), "reverses"),),
        Label("consequence", "the tree never picks Backward then (SUP-BACKWARD-BLOCKED); the sign of v is the law's"),
    ),
)

BY_ID: dict[str, CommandProperty] = {p.id: p for p in CATALOGUE}


def command_properties_for(variant: str) -> list[CommandProperty]:
    """The command-level properties that apply to ``variant``, in catalogue order."""
    return [p for p in CATALOGUE if variant in p.variants]


__all__ = ["BY_ID", "CATALOGUE", "PREMISES", "VIOLATIONS", "CommandProperty", "Forbid", "command_properties_for"]
