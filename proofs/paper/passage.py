"""The narrow passage (C to D) of a generated world: its doorway, whether a run went through it,
and the passage leg, the same world started just east of the doorway and facing it.

A full run that never comes near the doorway says nothing about the passage; the leg asks the
passage question alone (is the doorway passable by this configuration?), so a reduction of D_s
is judged where it matters.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from nav_impl.sim.collision import Footprint, clearance
from nav_impl.sim.deadlock import Limits
from nav_impl.sim.kinematics import Pose
from nav_impl.sim.world import Segment, World
from spec.params import Params

#: Where the leg starts: the first of these distances east of the doorway's middle (facing west)
#: at which the footprint keeps LEG_CLEAR_M from every obstacle.
LEG_STARTS_M = (0.8, 1.0, 0.6, 1.2)
LEG_CLEAR_M = 0.1
#: Off the doorway's centre line by this much, and turned by this much off due west: on the exact
#: centre line every reading pair is mirror-equal, and exact ties (a measure-zero start) would decide
#: the leg instead of the passage.
LEG_OFFSET_M = 0.02
LEG_TURN_RAD = 0.03
#: The leg runs from just outside the doorway to the target 0.9-1.1 m inside: 60 s is ample.
LEG_LIMITS = Limits(time_limit_s=60.0)


@dataclass(frozen=True)
class Doorway:
    """The pocket's east mouth: the wall line x, the opening [low, high] in y, and the pocket box."""

    x_m: float
    low_m: float
    high_m: float
    pocket: tuple[float, float, float, float]  # x0, x1, y0, y1 of the walled pocket around E

    @property
    def width_m(self) -> float:
        """The doorway's width."""
        return self.high_m - self.low_m

    def entered(self, poses: np.ndarray) -> bool:
        """Whether the robot's centre was ever inside the pocket (the doorway is its only opening)."""
        x0, x1, y0, y1 = self.pocket
        x, y = poses[:, 0], poses[:, 1]
        return bool(np.any((x > x0) & (x < x1) & (y > y0) & (y < y1)))


def doorway(world: World) -> Doorway:
    """The doorway of a world drawn by ``proofs.paper.worlds`` (its first five obstacles are the
    pocket: west, north and south walls, then the two walls either side of the doorway)."""
    west, north, south, lower, upper = world.obstacles[:5]
    assert all(isinstance(s, Segment) for s in (west, north, south, lower, upper)), "not a generated paper world"
    assert isinstance(west, Segment) and isinstance(north, Segment) and isinstance(south, Segment)
    assert isinstance(lower, Segment) and isinstance(upper, Segment)
    x1 = lower.ax_m
    return Doorway(x1, lower.by_m, upper.ay_m, (west.ax_m, x1, south.ay_m, north.ay_m))


def leg_start(world: World, params: Params) -> Pose | None:
    """The passage leg's start pose, or None when no listed distance leaves the footprint clear."""
    door, fp = doorway(world), Footprint.of(params)
    mid = (door.low_m + door.high_m) / 2
    for d in LEG_STARTS_M:
        pose = (door.x_m + d, mid + LEG_OFFSET_M, math.pi - LEG_TURN_RAD)
        if clearance(world, fp, pose)[0] >= LEG_CLEAR_M:
            return pose
    return None


__all__ = ["LEG_LIMITS", "LEG_STARTS_M", "Doorway", "doorway", "leg_start"]
