"""Hypothesis strategies for obstacle worlds, each with a collision-free start and a goal.

Every world is drawn in the task frame: the robot starts at the origin with a drawn heading and
the goal lies on the +x axis. Families, each aimed at a way a reactive sonar controller fails:

- ``clutter``: boxes and bins scattered around the route;
- ``corridor``: two parallel walls along the route, with a little clutter inside;
- ``passage``: a wall across the route with one gap, narrow or wide, thin or thick;
- ``u_trap``: a U open toward the robot with the goal behind its back wall;
- ``poles``: thin poles near the route, some exactly between two neighbouring beams;
- ``surrounded``: the goal ringed by obstacles with gaps;
- ``echoes``: poles placed at the echo points of a drawn sonar vector (``proofs.fuzz.strategies``), so that
  the first scan reads that vector: readings on every rule threshold, 0 and range_max.

After drawing, any obstacle that touches the start footprint (plus ``START_MARGIN_M``) or comes
within the footprint's reach of the goal is dropped, so every case is a valid task.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from hypothesis import strategies as st

from nav_impl.sim.collision import Footprint, clearance
from nav_impl.sim.kinematics import Pose
from nav_impl.sim.world import Circle, Obstacle, Segment, World, box
from proofs.fuzz.strategies import sonar_vectors
from spec.params import Params

START_MARGIN_M = 0.02
FAMILIES = ("clutter", "corridor", "passage", "u_trap", "poles", "surrounded", "echoes")


@dataclass(frozen=True)
class FuzzCase:
    """A drawn task: which family made it, the world, the start pose and the goal."""

    family: str
    world: World
    start: Pose
    goal: tuple[float, float]


def _valid(obstacles: list[Obstacle], start: Pose, goal: tuple[float, float], params: Params) -> tuple[Obstacle, ...]:
    """The obstacles that leave the start footprint and the goal clear."""
    fp = Footprint.of(params)
    keep = []
    for ob in obstacles:
        w = World((ob,))
        if clearance(w, fp, start)[0] <= START_MARGIN_M:
            continue
        if float(w.distance_to_points(goal[0], goal[1])) <= fp.reach_m + 0.05:
            continue
        keep.append(ob)
    return tuple(keep)


def _coord(lo: float, hi: float) -> st.SearchStrategy[float]:
    # Rounded to millimetres: shrunk worlds read well and survive any JSON round trip.
    return st.floats(lo, hi, allow_nan=False).map(lambda x: round(x, 3))


_heading = st.one_of(st.just(0.0), _coord(-1.2, 1.2), _coord(-math.pi, math.pi))
_length = _coord(1.5, 5.0)


_size = _coord(0.05, 0.4)


@st.composite
def _blob(
    draw: st.DrawFn, x: st.SearchStrategy[float], y: st.SearchStrategy[float], size: st.SearchStrategy[float] = _size
) -> Obstacle:
    """A bin (circle) or a box at a drawn place."""
    cx, cy, s = draw(x), draw(y), draw(size)
    if draw(st.booleans()):
        return Circle(cx, cy, max(s, 0.005))
    return box(cx, cy, s, draw(_coord(0.05, 0.4)), draw(_coord(0.0, math.pi / 2)))


def _wall(x0: float, y0: float, x1: float, y1: float, thickness: float) -> Obstacle:
    """A thin wall (segment) or, with thickness, a box along it."""
    if thickness <= 0.0:
        return Segment(x0, y0, x1, y1)
    cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
    return box(cx, cy, math.hypot(x1 - x0, y1 - y0) / 2, thickness / 2, math.atan2(y1 - y0, x1 - x0))


_thickness = st.one_of(st.just(0.0), _coord(0.05, 0.3))


@st.composite
def clutter(draw: st.DrawFn, params: Params) -> FuzzCase:
    """Scattered boxes and bins."""
    length, heading = draw(_length), draw(_heading)
    obs = draw(st.lists(_blob(_coord(-0.5, length + 0.5), _coord(-1.5, 1.5)), min_size=1, max_size=10))
    return _case("clutter", obs, heading, length, params)


@st.composite
def corridor(draw: st.DrawFn, params: Params) -> FuzzCase:
    """Two walls along the route, optionally with clutter inside."""
    length, heading = draw(_length), draw(_coord(-0.5, 0.5))
    width, offset, t = draw(_coord(0.6, 2.0)), draw(_coord(-0.2, 0.2)), draw(_thickness)
    half = width / 2
    obs = [
        _wall(-1.0, offset + half + t / 2, length + 1.0, offset + half + t / 2, t),
        _wall(-1.0, offset - half - t / 2, length + 1.0, offset - half - t / 2, t),
    ]
    obs += draw(st.lists(_blob(_coord(0.5, length), _coord(offset - half, offset + half), _coord(0.03, 0.2)), max_size=3))
    return _case("corridor", obs, heading, length, params)


@st.composite
def passage(draw: st.DrawFn, params: Params) -> FuzzCase:
    """A wall across the route with one gap."""
    length, heading = draw(_coord(2.0, 5.0)), draw(_heading)
    x = draw(_coord(0.8, length - 0.8))
    gap, centre, t = draw(_coord(0.4, 1.6)), draw(_coord(-1.0, 1.0)), draw(_thickness)
    obs = [_wall(x, -3.0, x, centre - gap / 2, t), _wall(x, centre + gap / 2, x, 3.0, t)]
    return _case("passage", obs, heading, length, params)


@st.composite
def u_trap(draw: st.DrawFn, params: Params) -> FuzzCase:
    """A U open toward the robot, the goal behind its back wall."""
    x, depth, width = draw(_coord(0.8, 2.5)), draw(_coord(0.4, 1.5)), draw(_coord(0.7, 2.2))
    behind, yc, t, heading = draw(_coord(0.5, 1.5)), draw(_coord(-0.5, 0.5)), draw(_thickness), draw(_heading)
    length = round(x + depth + behind, 3)
    top, bot, back = yc + width / 2, yc - width / 2, x + depth
    obs = [_wall(x, top, back, top, t), _wall(back, top, back, bot, t), _wall(back, bot, x, bot, t)]
    return _case("u_trap", obs, heading, length, params)


@st.composite
def poles(draw: st.DrawFn, params: Params) -> FuzzCase:
    """Thin poles near the route; some on the bisector between two neighbouring beams."""
    length, heading = draw(_length), draw(_heading)
    radius = _coord(0.005, 0.04)
    obs: list[Obstacle] = [
        Circle(x, y, max(r, 0.005))
        for x, y, r in draw(st.lists(st.tuples(_coord(0.4, length - 0.2), _coord(-0.6, 0.6), radius), max_size=4))
    ]
    sonars = params.sensors.sonars
    for j, dist, r in draw(
        st.lists(st.tuples(st.integers(0, len(sonars) - 2), _coord(0.3, 2.0), radius), min_size=1 if not obs else 0, max_size=4)
    ):
        bearing = heading + (sonars[j].delta_rad + sonars[j + 1].delta_rad) / 2
        obs.append(Circle(round(dist * math.cos(bearing), 3), round(dist * math.sin(bearing), 3), max(r, 0.005)))
    return _case("poles", obs, heading, length, params)


@st.composite
def surrounded(draw: st.DrawFn, params: Params) -> FuzzCase:
    """The goal ringed by obstacles, some of them left out to make gaps."""
    length, heading = draw(_length), draw(_heading)
    count, ring, phase = draw(st.integers(3, 10)), draw(_coord(0.6, 1.6)), draw(_coord(0.0, 2 * math.pi))
    present = draw(st.lists(st.booleans(), min_size=count, max_size=count))
    obs: list[Obstacle] = []
    for k in range(count):
        if present[k]:
            a = phase + 2 * math.pi * k / count
            x, y = round(length + ring * math.cos(a), 3), round(ring * math.sin(a), 3)
            obs.append(draw(_blob(st.just(x), st.just(y), _coord(0.1, 0.35))))
    return _case("surrounded", obs, heading, length, params)


def echo_poles(params: Params, readings: list[float], heading: float, radius_m: float) -> list[Circle]:
    """Poles whose near faces lie at the echo points of ``readings`` seen from (0, 0, heading):
    sensor i's pole sits radius_m beyond its echo point on its ray, so the ray meets it at d_i."""
    out = []
    c, s = math.cos(heading), math.sin(heading)
    for sonar, di in zip(params.sensors.sonars, readings):
        if di >= params.range_max_m:
            continue
        a = heading + sonar.delta_rad
        sx, sy = c * sonar.x_m - s * sonar.y_m, s * sonar.x_m + c * sonar.y_m
        out.append(Circle(sx + (di + radius_m) * math.cos(a), sy + (di + radius_m) * math.sin(a), radius_m))
    return out


@st.composite
def echoes(draw: st.DrawFn, params: Params) -> FuzzCase:
    """Poles at the echo points of a drawn sonar vector, seen from the start."""
    length, heading = draw(_length), draw(_heading)
    obs: list[Obstacle] = list(echo_poles(params, draw(sonar_vectors(params, ties=False)), heading, draw(_coord(0.01, 0.15))))
    return _case("echoes", obs, heading, length, params)


def _case(family: str, obs: list[Obstacle], heading: float, length: float, params: Params) -> FuzzCase:
    start = (0.0, 0.0, heading)
    goal = (length, 0.0)
    return FuzzCase(family, World(_valid(obs, start, goal, params)), start, goal)


_BUILDERS = {
    "clutter": clutter,
    "corridor": corridor,
    "passage": passage,
    "u_trap": u_trap,
    "poles": poles,
    "surrounded": surrounded,
    "echoes": echoes,
}


def families() -> tuple[str, ...]:
    """Every world family: the built-in FAMILIES, then any a plugin added (navproof.plugins)."""
    return tuple(_BUILDERS)


def fuzz_cases(params: Params, families: tuple[str, ...] = FAMILIES) -> st.SearchStrategy[FuzzCase]:
    """A case from one of ``families``, drawn evenly (hypothesis shrinks toward the first)."""
    assert families and set(families) <= set(_BUILDERS), families
    return st.sampled_from(families).flatmap(lambda f: _BUILDERS[f](params))


__all__ = [
    "FAMILIES",
    "FuzzCase",
    "clutter",
    "corridor",
    "echo_poles",
    "echoes",
    "fuzz_cases",
    "passage",
    "poles",
    "surrounded",
    "u_trap",
]
