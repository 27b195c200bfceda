"""Planted failure classes: wide boxes of world parameters, each hiding one way the controller fails.

A class maps a point of its box (``proofs.fuzz.optimise.Box``) to a task (obstacles, start, goal,
and for a trap the region it traps the robot in) and says when an episode shows its failure. The
boxes span the generated families' own ranges (goals 1.5-5.5 m away, any start heading, obstacles
anywhere within 1.5 m of the route, any orientation), so a failure is rare for uniform sampling,
as in a real campaign; ``benchmarks/bench_robustness.py`` measures how much sooner the
robustness-guided optimiser finds one than uniform random search over the same box.

- ``pole between beams``: one pole of radius 5 mm-0.4 m; the failure is touching it at a point
  between two beams (the finding's sector ``gap i-j``, ``nav_impl.sim.contact``);
- ``wall end at a front corner``: one wall of any angle and length; touching it within 2 cm of one
  of its ends with a front corner of the footprint;
- ``U-trap``: a U of any orientation; a deadlock rule firing while the robot is inside the U, in a
  world where the goal lies behind the U's back wall and a disk of radius R + D_s can reach it;
- ``Pause trap``: a passage between two parallel walls 0.4-3 m apart; a stall spent in Pause inside
  it, in a world where the straight route to the goal runs through the passage and a disk of radius
  R + D_s can reach the goal.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from nav_impl.controller import Controller
from nav_impl.fast import run_episode
from nav_impl.geometry import Array
from nav_impl.sim.collision import Footprint, clearance
from nav_impl.sim.contact import contact_sector, touching_point
from nav_impl.sim.deadlock import Limits
from nav_impl.sim.episode import Episode
from nav_impl.sim.kinematics import Pose
from nav_impl.sim.reachability import reachable
from nav_impl.sim.sonar import SonarModel, sonar_model
from nav_impl.sim.world import Circle, Obstacle, Segment, World
from proofs.fuzz.optimise import Box
from proofs.fuzz.robustness import FAR_M, TRAP_WEIGHT_PER_M, clearance_robustness, trap_robustness
from spec.configs import Config
from spec.derived import zone_m

#: Episode limits of the planted tasks (goals lie at most 5.5 m away).
PLANTED_LIMITS = Limits(time_limit_s=60.0, stall_s=3.0, progress_window_s=15.0, progress_m=0.05)
#: How near a wall's end the touching point of a "wall end" collision lies.
END_TOL_M = 0.02
#: Robustness of a collision of another class (a pole touched inside a beam or beside the array): just above 0.
OTHER_M = 0.005
#: Resolution (m) of the largest disk radius that reaches the goal, in the traps' robustness.
REACH_TOL_M = 0.01
#: Robustness of a point whose task is invalid (the start footprint or the goal blocked).
INVALID = FAR_M


@dataclass(frozen=True)
class Region:
    """A rectangle of the world (centre, heading, half extents): where a trap holds the robot."""

    x_m: float
    y_m: float
    angle_rad: float
    half_x_m: float
    half_y_m: float

    def distance(self, x: float, y: float) -> float:
        """Distance in metres from (x, y) to the rectangle (0 inside)."""
        c, s = math.cos(self.angle_rad), math.sin(self.angle_rad)
        dx, dy = x - self.x_m, y - self.y_m
        u, v = c * dx + s * dy, -s * dx + c * dy
        return math.hypot(max(abs(u) - self.half_x_m, 0.0), max(abs(v) - self.half_y_m, 0.0))


@dataclass(frozen=True)
class Task:
    """What one point of a box makes: the world, start, goal and the trap's region (None: a collision class)."""

    world: World
    start: Pose
    goal: tuple[float, float]
    region: Region | None = None
    #: How far (m) the world is from the class's own condition on it (0: it holds): the goal behind
    #: a U's back wall, the straight route through a passage.
    unmet_m: float = 0.0


def _along(u: float, length_m: float) -> float:
    """A place along the route, ``u`` metres from the route's midpoint."""
    return length_m / 2 + u


def _turned(x: float, y: float, angle: float, cx: float, cy: float) -> tuple[float, float]:
    c, s = math.cos(angle), math.sin(angle)
    return cx + c * x - s * y, cy + s * x + c * y


def _pole(x: Array) -> Task:
    length, heading, u, y, radius = map(float, x)
    return Task(World((Circle(_along(u, length), y, radius),)), (0.0, 0.0, heading), (length, 0.0))


def _wall(x: Array) -> Task:
    length, heading, u, y, angle, wall = map(float, x)
    ex = _along(u, length)
    seg = Segment(ex, y, ex + wall * math.cos(angle), y + wall * math.sin(angle))
    return Task(World((seg,)), (0.0, 0.0, heading), (length, 0.0))


def _u_trap(x: Array) -> Task:
    length, heading, u, yc, angle, depth, width = map(float, x)
    cx = _along(u, length)
    # In the U's own frame its mouth faces -x and its back wall stands at +depth/2.
    corners = [(-depth / 2, width / 2), (depth / 2, width / 2), (depth / 2, -width / 2), (-depth / 2, -width / 2)]
    q = [_turned(px, py, angle, cx, yc) for px, py in corners]
    walls: list[Obstacle] = [Segment(*q[k], *q[k + 1]) for k in range(3)]
    # Behind the back wall: the strip of the U's width reaching 3 m beyond it.
    bx, by = _turned(depth / 2 + 1.5, 0.0, angle, cx, yc)
    behind = Region(bx, by, angle, 1.5, width / 2).distance(length, 0.0)
    region = Region(cx, yc, angle, depth / 2, width / 2)
    return Task(World(tuple(walls)), (0.0, 0.0, heading), (length, 0.0), region, behind)


def _pause_trap(x: Array) -> Task:
    length, heading, u, yc, angle, width, long = map(float, x)
    cx = _along(u, length)
    walls: list[Obstacle] = []
    for side in (1.0, -1.0):
        a = _turned(-long / 2, side * width / 2, angle, cx, yc)
        b = _turned(long / 2, side * width / 2, angle, cx, yc)
        walls.append(Segment(*a, *b))
    region = Region(cx, yc, angle, long / 2, width / 2)
    # On the way: the straight route from start to goal runs through the passage.
    off_route = min(region.distance(t * length, 0.0) for t in np.linspace(0.0, 1.0, 41))
    return Task(World(tuple(walls)), (0.0, 0.0, heading), (length, 0.0), region, float(off_route))


def reach_shortfall(task: Task, radius_m: float) -> float:
    """How much smaller than ``radius_m`` (m) the largest disk that can travel from the task's start
    to its goal is, to ``REACH_TOL_M`` by bisection: 0 exactly when a disk of ``radius_m`` can."""
    start = (task.start[0], task.start[1])
    if reachable(task.world, start, task.goal, radius_m):
        return 0.0
    lo, hi = 0.0, radius_m  # a disk of radius lo can reach the goal (a point always can), one of hi cannot
    while hi - lo > REACH_TOL_M:
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if reachable(task.world, start, task.goal, mid) else (lo, mid)
    return radius_m - lo


def _at_front_corner_of_wall_end(task: Task, episode: Episode, fp: Footprint) -> float:
    """How far (m) a collision's touching point lies from being a wall end at a front corner."""
    assert episode.contact is not None
    seg = task.world.obstacles[episode.contact.obstacle]
    assert isinstance(seg, Segment)
    px, py = touching_point(seg, fp, episode.contact.pose)
    # The wall ends in the body frame of the contact pose, where the touching point is given.
    x, y, th = episode.contact.pose
    c, s = math.cos(th), math.sin(th)
    seg_ends = ((seg.ax_m, seg.ay_m), (seg.bx_m, seg.by_m))
    ends = [(c * (ax - x) + s * (ay - y), -s * (ax - x) + c * (ay - y)) for ax, ay in seg_ends]
    end = min(math.hypot(px - ex, py - ey) for ex, ey in ends)
    front = fp.offset_x_m + fp.half_length_m
    corner = min(math.hypot(px - front, py - side * fp.half_width_m) for side in (1.0, -1.0))
    return max(end, corner)


@dataclass(frozen=True)
class Planted:
    """A failure class: its box, the task a point makes and what counts as its failure."""

    name: str
    box: Box
    task: Callable[[Array], Task]
    failure: str  # "gap collision", "wall end", "deadlock" (inside the region) or "pause" (a stall in Pause inside it)
    family: str  # the world family its box makes, as a campaign's guided arm names it

    def robustness(self, task: Task, episode: Episode, config: Config, sonar: SonarModel) -> float:
        """The class's robustness of an episode under ``sonar``: at most 0 exactly when it shows the class's failure."""
        fp = Footprint.of(config.params)
        if self.failure == "gap collision":
            if episode.contact is None:
                return clearance_robustness(episode, config.params.range_max_m)
            ob = task.world.obstacles[episode.contact.obstacle]
            where = contact_sector(ob, fp, episode, config.params, sonar.aperture_rad)
            return 0.0 if where.startswith("gap") else OTHER_M
        if self.failure == "wall end":
            if episode.contact is None:
                return clearance_robustness(episode, config.params.range_max_m)
            # Touched elsewhere on the wall: positive, smaller the nearer the touch was to a wall end at a corner.
            miss = _at_front_corner_of_wall_end(task, episode, fp)
            return 0.0 if miss <= END_TOL_M else miss - END_TOL_M
        assert task.region is not None
        pause = self.failure == "pause"
        trapped = trap_robustness(episode, task.goal, task.region.distance, PLANTED_LIMITS, config.params.period_s, pause=pause)
        # Both must hold, trapped and the class's condition on the world: the robustness of a conjunction.
        value = max(trapped, TRAP_WEIGHT_PER_M * task.unmet_m)
        if value > 0.0:
            return value
        # Trapped, but it counts only where a disk of radius R + D_s could have reached the goal: short
        # of that, the nearer the largest disk that can reach it comes to R + D_s, the nearer the failure.
        return TRAP_WEIGHT_PER_M * reach_shortfall(task, zone_m(config.params))


def _box(*sides: tuple[str, float, float]) -> Box:
    return Box(tuple(n for n, _, _ in sides), tuple(lo for _, lo, _ in sides), tuple(hi for _, _, hi in sides))


_ROUTE = (("goal_m", 1.5, 5.5), ("heading_rad", -math.pi, math.pi), ("x_m", -5.0, 5.0), ("y_m", -5.0, 5.0))

PLANTED = (
    Planted("pole between beams", _box(*_ROUTE, ("radius_m", 0.005, 0.4)), _pole, "gap collision", "one_pole"),
    Planted(
        "wall end at a front corner",
        _box(*_ROUTE, ("angle_rad", -math.pi, math.pi), ("wall_m", 0.2, 3.0)),
        _wall,
        "wall end",
        "one_wall",
    ),
    Planted(
        "U-trap",
        _box(*_ROUTE, ("angle_rad", -math.pi, math.pi), ("depth_m", 0.4, 1.5), ("width_m", 0.7, 2.2)),
        _u_trap,
        "deadlock",
        "one_u",
    ),
    Planted(
        "Pause trap",
        _box(*_ROUTE, ("angle_rad", -math.pi / 2, math.pi / 2), ("width_m", 0.4, 3.0), ("length_m", 0.3, 3.0)),
        _pause_trap,
        "pause",
        "one_passage",
    ),
)


class Runner:
    """Runs the episodes of one planted class (compiled loop) and scores them; counts the episodes run."""

    def __init__(self, planted: Planted, config: Config, sensor: str) -> None:
        self.planted = planted
        self.config = config
        self.controller = Controller(config.variant, config.params, law=config.law, policy_name=config.policy)
        self.sonar = sonar_model(sensor)
        self.footprint = Footprint.of(config.params)
        self.episodes = 0

    def episode(self, x: Array) -> tuple[Task, Episode | None]:
        """The point's task and its episode (None when the task is invalid: start or goal blocked)."""
        task = self.planted.task(np.asarray(x, dtype=float))
        if clearance(task.world, self.footprint, task.start)[0] <= 0.02:
            return task, None
        if float(task.world.distance_to_points(*task.goal)) <= self.footprint.reach_m + 0.05:
            return task, None
        self.episodes += 1
        return task, run_episode(self.controller, task.world, task.start, task.goal, self.sonar, limits=PLANTED_LIMITS)

    def robustness(self, x: Array) -> float:
        """At most 0 exactly when the point's episode shows the class's failure (an invalid task: ``INVALID``)."""
        task, ep = self.episode(x)
        return INVALID if ep is None else self.planted.robustness(task, ep, self.config, self.sonar)


__all__ = ["END_TOL_M", "INVALID", "PLANTED", "PLANTED_LIMITS", "Planted", "Region", "Runner", "Task", "reach_shortfall"]
