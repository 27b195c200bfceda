"""The touching point of a collision and the sonar sector it lies in."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import assume, given
from hypothesis import strategies as st

from nav_impl.controller import Controller
from nav_impl.sim.collision import Footprint, clearance
from nav_impl.sim.contact import contact_sector, sector, touching_point
from nav_impl.sim.episode import run_episode
from nav_impl.sim.sonar import sonar_model
from nav_impl.sim.world import Circle, Obstacle, Segment, World, box
from proofs.fuzz.strategies import poses
from spec.params import CORRECTED

FP = Footprint.of(CORRECTED)
CONE = math.radians(25.0)


def _box_distance(point: tuple[float, float]) -> float:
    """Distance of a body-frame point to the footprint rectangle."""
    bx, by = point[0] - FP.offset_x_m, point[1]
    return math.hypot(max(abs(bx) - FP.half_length_m, 0.0), max(abs(by) - FP.half_width_m, 0.0))


def _world_point(point: tuple[float, float], pose: tuple[float, float, float]) -> tuple[float, float]:
    c, s = math.cos(pose[2]), math.sin(pose[2])
    return pose[0] + c * point[0] - s * point[1], pose[1] + s * point[0] + c * point[1]


def _segment(ax: float, ay: float, length: float, angle: float) -> Segment:
    return Segment(ax, ay, ax + length * math.cos(angle), ay + length * math.sin(angle))


obstacles = st.one_of(
    st.builds(Circle, st.floats(-3, 3), st.floats(-3, 3), st.floats(0.01, 0.5)),
    st.builds(_segment, st.floats(-3, 3), st.floats(-3, 3), st.floats(0.05, 3), st.floats(-3, 3)),
    st.builds(box, st.floats(-3, 3), st.floats(-3, 3), st.floats(0.05, 1), st.floats(0.05, 1), st.floats(-3, 3)),
)


@given(obstacles, poses(2.0))
def test_touching_point_realises_the_clearance(obstacle: Obstacle, pose: tuple[float, float, float]) -> None:
    """The touching point's distance to the footprint is the footprint's clearance to the obstacle."""
    want, _ = clearance(World((obstacle,)), FP, pose)
    assume(want > 1e-6)
    got = _box_distance(touching_point(obstacle, FP, pose))
    assert math.isclose(got, want, rel_tol=1e-9, abs_tol=1e-9)


@given(st.floats(0.01, 0.5), poses(2.0))
def test_touching_point_of_a_circle_lies_on_it(radius: float, pose: tuple[float, float, float]) -> None:
    """A circle clear of the footprint touches it at a point of its own boundary."""
    c = Circle(pose[0] + 1.5, pose[1] - 0.5, radius)
    x, y = _world_point(touching_point(c, FP, pose), pose)
    assert math.isclose(math.hypot(x - c.x_m, y - c.y_m), radius, rel_tol=1e-9)


def test_pole_dead_ahead_comes_through_the_middle_gap() -> None:
    """A thin pole dead ahead lies between sonars 3 and 4 (+-10 degrees) under both the ray and the cone model."""
    pole = Circle(0.4, 0.0, 0.016)
    got = [sector(touching_point(pole, FP, (0.0, 0.0, 0.0)), CORRECTED, a) for a in (0.0, CONE)]
    assert got == ["gap 3-4", "gap 3-4"]


def test_a_pole_unseen_at_every_scan_comes_through_the_gap_it_was_in() -> None:
    """A thin pole that no cone scan sees reads as its gap, though it reaches beam 2 within the last control period."""
    pole = Circle(0.283, 0.103, 0.006)  # 6 cm ahead of the front, between the cones of sonars 2 and 3
    cone = sonar_model("cone")
    ep = run_episode(Controller("corrected", CORRECTED), World((pole,)), (0.0, 0.0, 0.0), (2.0, 0.0), cone)
    assert ep.outcome == "collision" and ep.contact is not None and bool(np.all(ep.readings == CORRECTED.range_max_m))
    assert sector(touching_point(pole, FP, ep.contact.pose), CORRECTED, cone.aperture_rad) == "beam 2"
    assert contact_sector(pole, FP, ep, CORRECTED, cone.aperture_rad) == "gap 2-3"


def test_point_on_a_beam_axis_is_inside_that_beam() -> None:
    """A point on sonar 2's axis 1 m out is inside beam 2 of the cone model."""
    s = CORRECTED.sensors[2]
    p = (s.x_m + math.cos(s.delta_rad), s.y_m + math.sin(s.delta_rad))
    assert sector(p, CORRECTED, CONE) == "beam 2"


def test_point_behind_the_robot_is_outside_the_array() -> None:
    """A point behind the body lies in no beam and no gap of the forward array."""
    assert sector((-1.0, 0.0), CORRECTED, CONE) == "outside"
