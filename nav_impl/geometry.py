"""Eq. 3-8: sonar points in the body and world frames, D_i, sensor poses, rho, gamma and xi.

Geometry for the simulator (sonar casting, echo points for plots), the goal's polar coordinates
the controller is given, and the IMPL-EQ-3/6/7/8 checks. Not the decision: the D_i the controller
acts on are the compiled ``spec.pipeline`` (Eq. 5 and the clip generated from ``eq5_distance``).

Every function takes numpy arrays (or floats) and broadcasts over leading batch axes; the sensor
axis, where there is one, is the last axis.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from spec.params import Params

Array = NDArray[np.float64]


def _sensor_columns(params: Params) -> tuple[Array, Array, Array]:
    s = params.sensors.sonars
    return (np.array([x.x_m for x in s]), np.array([x.y_m for x in s]), np.array([x.delta_rad for x in s]))


def sonar_points_body(d: ArrayLike, params: Params) -> tuple[Array, Array]:
    """Eq. 3: (x_i^p, y_i^p) of the echo points in the body frame, for readings d[..., N]."""
    x, y, delta = _sensor_columns(params)
    d = np.asarray(d, dtype=float)
    return x + d * np.cos(delta), y + d * np.sin(delta)


def sensor_poses_world(pose: ArrayLike, params: Params) -> tuple[Array, Array, Array]:
    """Eq. 6: (X_i, Y_i, alpha_i) of every sensor for robot pose(s) (..., 3)."""
    pose = np.asarray(pose, dtype=float)
    X, Y, th = pose[..., 0:1], pose[..., 1:2], pose[..., 2:3]
    x, y, delta = _sensor_columns(params)
    c, s = np.cos(th), np.sin(th)
    return X + c * x - s * y, Y + s * x + c * y, th + delta


def body_to_world(pose: ArrayLike, xb: ArrayLike, yb: ArrayLike) -> tuple[Array, Array]:
    """Eq. 7: a body-frame point in the world frame for pose (X, Y, theta)."""
    pose = np.asarray(pose, dtype=float)
    X, Y, th = pose[..., 0], pose[..., 1], pose[..., 2]
    xb, yb = np.asarray(xb, dtype=float), np.asarray(yb, dtype=float)
    if xb.ndim > X.ndim:
        X, Y, th = X[..., None], Y[..., None], th[..., None]
    c, s = np.cos(th), np.sin(th)
    return X + xb * c - yb * s, Y + xb * s + yb * c


def world_to_body(pose: ArrayLike, Xw: ArrayLike, Yw: ArrayLike) -> tuple[Array, Array]:
    """Inverse of Eq. 7: a world point in the body frame of pose (X, Y, theta)."""
    pose = np.asarray(pose, dtype=float)
    X, Y, th = pose[..., 0], pose[..., 1], pose[..., 2]
    dx, dy = np.asarray(Xw, dtype=float) - X, np.asarray(Yw, dtype=float) - Y
    c, s = np.cos(th), np.sin(th)
    return c * dx + s * dy, -s * dx + c * dy


def wrap_angle(a: ArrayLike) -> Array:
    """An angle wrapped to (-pi, pi]."""
    a = np.asarray(a, dtype=float)
    w = np.mod(a + math.pi, 2 * math.pi) - math.pi
    return np.where(w == -math.pi, math.pi, w)


def goal_polar(pose: ArrayLike, goal: ArrayLike) -> tuple[Array, Array, Array]:
    """Eq. 8: (rho, gamma, xi) with gamma = atan2(Y_F - Y, X_F - X) and xi = gamma - theta,
    both wrapped to (-pi, pi]."""
    pose, goal = np.asarray(pose, dtype=float), np.asarray(goal, dtype=float)
    dx, dy = goal[..., 0] - pose[..., 0], goal[..., 1] - pose[..., 1]
    gamma = wrap_angle(np.arctan2(dy, dx))
    return np.hypot(dx, dy), gamma, wrap_angle(gamma - pose[..., 2])
