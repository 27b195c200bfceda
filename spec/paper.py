"""Section 4's experiment as data: each stated or derived fact with the paper line it comes from.

Line numbers are those of the OCR text (``region-partition-obstacle-avoidance-2009.txt``, one
paragraph a line). A constraint's ``basis`` says how much of it is the paper's: ``stated`` (a
number or fact printed in the text), ``derived`` (follows from stated facts and the paper's own
rules), ``estimate`` (a number navproof computes under a stated simplification, reported but never
used to reject a world) or ``reading`` (the text gives a word, e.g. "sparse", and navproof picks the threshold,
named in ``statement``). Fig. 7 is not in the OCR text, so no zone waypoint is known: every zone
is checked from the world's geometry, start and target alone.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

PAPER_FILE = "region-partition-obstacle-avoidance-2009.txt"

#: Section 4.2's numbers (lines 223 and 252).
START_POSE = (0.0, 0.0, 0.0)
TARGET = (5.5, 3.5)
TIME_S = 72.0
FINAL_POSE = (5.466, 3.496, 3.066)


@dataclass(frozen=True)
class VMaxReading:
    """One value of v_max, and whose value it is."""

    name: str
    v_max_mps: float
    label: str
    paper: bool  # a reading of the paper's lost value (True) or navproof's own choice


#: Line 219 reads "v_max = 0.523 rad/s, respectively": one of the two maxima was lost. 0.523 is
#: omega_max in rad/s (30 deg/s); v_max is either the same number in m/s (the sentence's
#: "respectively" over one printed value) or a rounder lost one (0.5 m/s).
V_MAX_READINGS: tuple[VMaxReading, ...] = (
    VMaxReading(
        "vmax-0.523", 0.523, "paper, reading 1: v_max = 0.523 m/s, the printed number read for both maxima (line 219)", True
    ),
    VMaxReading("vmax-0.5", 0.5, "paper, reading 2: v_max = 0.5 m/s, a lost round value (line 219 lost one number)", True),
    VMaxReading(
        "vmax-0.3", 0.3, "navproof's own choice: v_max = 0.3 m/s (a conservative indoor speed, not from the paper)", False
    ),
)


@dataclass(frozen=True)
class Source:
    """Where a constraint comes from: a line of the paper text and the words on it."""

    line: int
    quote: str


@dataclass(frozen=True)
class Constraint:
    """One checkable fact about the experiment's world or its run."""

    id: str
    applies_to: str  # world or run
    basis: str  # stated, derived, estimate or reading
    statement: str
    sources: tuple[Source, ...]


#: navproof's thresholds for the paper's words (each a ``reading``).
AB_LENGTH_M = 1.5  # how far the first leg runs straight from A (B is not given)
AB_CLEAR_M = 1.5  # "no obstacle": none within this of the first leg
BC_ROUTE_M = 0.8  # "densely cluttered": obstacles this close to the shortest route ...
BC_MIN_OBSTACLES = 5  # ... at least this many of them, outside A-B and the target's ring
DE_RING_M = 1.0  # "surrounded": obstacles within this of the target ...
DE_MIN_COVER = 0.5  # ... block at least this fraction of the bearings seen from the target
APPROACH_M = 0.6  # the final leg into the target, run along the final heading
RUN_TIME_TOL = 0.1  # a run's time matches 72 s within 10 %
RUN_POSE_TOL_M = 0.1  # a run's final position matches within 0.1 m ...
RUN_HEADING_TOL_RAD = 0.2  # ... and its heading within 0.2 rad

_S = Source
CONSTRAINTS: tuple[Constraint, ...] = (
    Constraint(
        "PAPER-START",
        "world",
        "stated",
        "The robot starts at A = (0, 0, 0).",
        (_S(223, "The robot's pose (position and orientation) at time t = 0 was (0, 0, 0)."),),
    ),
    Constraint(
        "PAPER-TARGET", "world", "stated", "The target is E = (5.5, 3.5).", (_S(223, "The target position was (5.5, 3.5)."),)
    ),
    Constraint(
        "PAPER-FINAL-POSE-FREE",
        "world",
        "derived",
        "The reported final pose (5.466, 3.496, 3.066) is collision-free for the 0.44 x 0.38 m footprint.",
        (_S(252, "the robot's pose was (5.466, 3.496, 3.066)"), _S(219, "$l_1 = 0.44$ m and $l_2 = 0.38$ m")),
    ),
    Constraint(
        "PAPER-ZONE-AB-FREE",
        "world",
        "reading",
        f"A to B is free: no obstacle within {AB_CLEAR_M:g} m of the straight first leg, {AB_LENGTH_M:g} m from A "
        "along the start heading.",
        (
            _S(225, "A to B: a sparse zone (less dense)"),
            _S(230, "the robot was able to move on a straight line because there was no obstacle"),
        ),
    ),
    Constraint(
        "PAPER-ZONE-BC-DENSE",
        "world",
        "reading",
        f"B to C is densely cluttered: at least {BC_MIN_OBSTACLES} obstacles lie within {BC_ROUTE_M:g} m of the shortest "
        f"R-clear route, outside the A-B leg and the target's {DE_RING_M:g} m ring.",
        (_S(226, "B to C: a densely cluttered zone"), _S(230, "in the presence of scattered obstacles (B to D)")),
    ),
    Constraint(
        "PAPER-ZONE-CD-PASSAGE",
        "world",
        "derived",
        "C to D is a passage that needs a reduced D_s: no route keeps the centre R + D_s = 0.32 m from every "
        "obstacle (Forward needs D_1, D_6 >= oP_1, so a gap narrower than 2 (R + D_s) = 0.64 m cannot be passed at "
        "D_s = 0.1 m), but one keeps it R = 0.22 m away (passable at D_s near 0).",
        (
            _S(227, "C to D: a narrow passage"),
            _S(252, "For a narrow passage, the robot could move through the passageway by reducing D_s to a small value."),
            _S(131, "D_s is the security distance (0.1 m has been set)"),
            _S(172, "The conditions that allow the robot to move forward are"),
        ),
    ),
    Constraint(
        "PAPER-ZONE-DE-SURROUNDED",
        "world",
        "reading",
        f"D to E: the target is surrounded: obstacles within {DE_RING_M:g} m of E block at least "
        f"{DE_MIN_COVER:.0%} of the bearings seen from E.",
        (_S(228, "D to E: a zone in which the target is surrounded by obstacles"),),
    ),
    Constraint(
        "PAPER-APPROACH-FORWARD",
        "world",
        "derived",
        f"Forward-only steering ends at heading 3.066 rad, so the robot drove into E heading west: the last "
        f"{APPROACH_M:g} m east of E along that heading is collision-free for the footprint.",
        (
            _S(252, "only the forward zone of the mobile robot was considered, hence, the moving direction is"),
            _S(252, "(5.466, 3.496, 3.066)"),
        ),
    ),
    Constraint(
        "PAPER-MEAN-SPEED",
        "world",
        "derived",
        "72 s is within the speed bound: the mean speed it implies over the shortest route that keeps the centre "
        "R = 0.22 m clear (that route's length over 72 s) is at most v_max at each paper reading; equivalently that "
        "route at v_max takes at most 72 s, a lower bound on any run's time since |v| <= v_max.",
        (_S(252, "This experiment took 72 s."), _S(188, "$|v| \\le v_{\\max}$")),
    ),
    Constraint(
        "PAPER-TIME-IDEAL",
        "world",
        "estimate",
        "The fastest route under Eq. 15-16 (v <= mu v_max, mu = min(1, d_obs / 4 m)) with d_obs the centre's "
        "distance to the nearest obstacle in any direction takes at most 72 s at each paper reading. An upper "
        "estimate, not a bound: the forward sonars' D_min is at least that distance, so a real run can be faster; "
        "a world that fails it is not ruled out, and the generator does not reject it.",
        (
            _S(252, "This experiment took 72 s."),
            _S(209, "(in this paper, $\\overline{d}_{\\min} = 4$ m)"),
            _S(219, "The maximum translational and rotational velocities were set to $v_{\\text{max}} = 0.523$ rad/s"),
        ),
    ),
    Constraint(
        "RUN-REACHED",
        "run",
        "stated",
        "The run reaches the target without collision.",
        (_S(252, "At the goal point, the robot's pose was"),),
    ),
    Constraint(
        "RUN-TIME",
        "run",
        "stated",
        f"The run takes 72 s, within {RUN_TIME_TOL:.0%}.",
        (_S(252, "This experiment took 72 s."),),
    ),
    Constraint(
        "RUN-FINAL-POSE",
        "run",
        "stated",
        f"The run ends at (5.466, 3.496, 3.066), within {RUN_POSE_TOL_M:g} m and {RUN_HEADING_TOL_RAD:g} rad.",
        (_S(252, "the robot's pose was (5.466, 3.496, 3.066)"),),
    ),
    Constraint(
        "RUN-FORWARD-ONLY",
        "run",
        "stated",
        "Every command drives forward or turns: v >= 0 (phi_d in [-pi/2, pi/2]).",
        (_S(252, "the moving direction is $\\varphi_d \\in [-\\pi/2, \\pi/2]$"),),
    ),
    Constraint(
        "RUN-SPEED-BOUND",
        "run",
        "stated",
        "Every command keeps |v| <= v_max and |omega| <= omega_max.",
        (_S(188, "$|v| \\le v_{\\max}$ and $|\\omega| \\le \\omega_{\\max}$"),),
    ),
    Constraint(
        "RUN-MEAN-SPEED",
        "run",
        "derived",
        "The run's mean speed (path length over time) is at least the paper robot's: the straight distance from A "
        "to its final position over 72 s.",
        (_S(252, "This experiment took 72 s."), _S(252, "the robot's pose was (5.466, 3.496, 3.066)")),
    ),
)

BY_ID: dict[str, Constraint] = {c.id: c for c in CONSTRAINTS}


def implied_mean_speed_mps(length_m: float) -> float:
    """The mean speed a route of ``length_m`` needs to take the paper's 72 s."""
    return length_m / TIME_S


#: The straight distance from A to the paper's final position, and the least mean speed the paper's
#: robot had: it covered at least that distance in 72 s.
STRAIGHT_M = math.hypot(FINAL_POSE[0] - START_POSE[0], FINAL_POSE[1] - START_POSE[1])
STRAIGHT_MEAN_SPEED_MPS = implied_mean_speed_mps(STRAIGHT_M)
