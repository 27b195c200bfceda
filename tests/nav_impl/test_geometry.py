"""Eq. 3-8 are mutually consistent: D_i is the norm of the echo point, Eq. 6 and Eq. 7 agree."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from nav_impl.geometry import (
    body_to_world,
    goal_polar,
    sensor_poses_world,
    sonar_points_body,
    world_to_body,
    wrap_angle,
)
from spec.params import PAPER
from tests.nav_impl.reference import center_distance

readings = st.lists(st.floats(0.0, 5.0), min_size=8, max_size=8)
poses = st.tuples(st.floats(-50, 50), st.floats(-50, 50), st.floats(-10, 10))


@given(d=readings)
def test_eq5_is_the_norm_of_eq3(d: list[float]) -> None:
    """D_i from Eq. 5 equals |(x_i^p, y_i^p)| from Eq. 3 and 4."""
    xp, yp = sonar_points_body(d, PAPER)
    assert np.allclose(center_distance(d, PAPER), np.hypot(xp, yp), rtol=1e-12, atol=1e-12)


@given(d=readings, pose=poses)
def test_eq6_ray_meets_eq7_point(d: list[float], pose: tuple[float, float, float]) -> None:
    """Walking d_i along alpha_i from the Eq. 6 sensor pose reaches the Eq. 7 world echo point."""
    X, Y, a = sensor_poses_world(pose, PAPER)
    xp, yp = sonar_points_body(d, PAPER)
    Xp, Yp = body_to_world(pose, xp, yp)
    assert np.allclose(X + np.asarray(d) * np.cos(a), Xp, atol=1e-9)
    assert np.allclose(Y + np.asarray(d) * np.sin(a), Yp, atol=1e-9)


@given(pose=poses, x=st.floats(-10, 10), y=st.floats(-10, 10))
def test_world_to_body_inverts_eq7(pose: tuple[float, float, float], x: float, y: float) -> None:
    """world_to_body undoes body_to_world."""
    Xw, Yw = body_to_world(pose, x, y)
    xb, yb = world_to_body(pose, Xw, Yw)
    assert math.isclose(float(xb), x, abs_tol=1e-9) and math.isclose(float(yb), y, abs_tol=1e-9)


@given(a=st.floats(-100, 100))
def test_wrap_is_half_open(a: float) -> None:
    """Wrapped angles lie in (-pi, pi] and differ from the input by a multiple of 2 pi."""
    w = float(wrap_angle(a))
    assert -math.pi < w <= math.pi
    k = (a - w) / (2 * math.pi)
    assert abs(k - round(k)) < 1e-9


def test_goal_straight_ahead_has_zero_bearing() -> None:
    """A goal on the robot's heading has xi = 0 and rho equal to the distance (Eq. 8)."""
    rho, gamma, xi = goal_polar((1.0, 1.0, math.pi / 4), (3.0, 3.0))
    assert math.isclose(float(rho), math.sqrt(8)) and abs(float(xi)) < 1e-12 and math.isclose(float(gamma), math.pi / 4)
