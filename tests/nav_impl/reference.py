"""An independent, hand-written numpy reference of the decision below the tree (Eq. 9, Eq. 13-16,
the arc law and the direction policies), for differential tests of the generated code.

The controller runs ``spec.pipeline`` compiled by ``nav_impl.compile``; nothing in nav_impl or
proofs imports this module. It was nav_impl's own implementation before the pipeline existed, and
stays here as a second, independently written oracle: the generated commands must match it at
every threshold (tests/nav_impl/test_velocity.py).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from nav_impl.geometry import Array
from spec.derived import eq5_constants, phi0
from spec.params import Params
from spec.pipeline import STEERING
from spec.regions import Regions, regions
from spec.rules import State


@dataclass(frozen=True)
class RegionMinima:
    """Eq. 9 over a batch: D^L, D^C, D^R and D_min, each shaped like the batch."""

    DL: Array
    DC: Array
    DR: Array
    Dmin: Array


def region_minima(D: ArrayLike, params: Params, reg: Regions | None = None) -> RegionMinima:
    """Eq. 9 for clipped distances D[..., N]."""
    reg = reg or regions(params)
    D = np.asarray(D, dtype=float)

    def m(idx: tuple[int, ...]) -> Array:
        return np.min(D[..., list(idx)], axis=-1)

    return RegionMinima(DL=m(reg.left), DC=m(reg.centre), DR=m(reg.right), Dmin=m(reg.all))


def arc_curvature(xk: ArrayLike, yk: ArrayLike) -> Array:
    """1/r of Eq. 13, i.e. 2 y_k / (x_k^2 + y_k^2); 0 on the x-axis, 0 at the origin."""
    xk, yk = np.asarray(xk, dtype=float), np.asarray(yk, dtype=float)
    n2 = xk * xk + yk * yk
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(n2 > 0.0, 2.0 * yk / np.where(n2 > 0.0, n2, 1.0), 0.0)


def arc_radius(xk: ArrayLike, yk: ArrayLike) -> Array:
    """Eq. 13: r = (x_k^2 + y_k^2) / (2 y_k); +inf for y_k = 0 (the straight line)."""
    xk, yk = np.asarray(xk, dtype=float), np.asarray(yk, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(yk != 0.0, (xk * xk + yk * yk) / (2.0 * np.where(yk != 0.0, yk, 1.0)), np.inf)


def arc_heading(xk: ArrayLike, yk: ArrayLike) -> Array:
    """Eq. 14: phi_d, the heading the robot has on reaching (x_k, y_k) along the circle of
    Eq. 13 driven forward from the origin. On the x-axis: 0 ahead (and at the origin), pi behind."""
    xk, yk = np.asarray(xk, dtype=float), np.asarray(yk, dtype=float)
    # Off the axis r may overflow to +-inf for subnormal y_k; atan2 then gives the right limit.
    off_axis = yk != 0.0
    with np.errstate(over="ignore", invalid="ignore"):
        r = np.where(off_axis, arc_radius(xk, yk), 0.0)
        on_arc = np.where(yk >= 0.0, np.arctan2(xk, r - yk), -np.arctan2(xk, yk - r))
    on_axis = np.where(xk < 0.0, math.pi, 0.0)
    return np.where(off_axis, on_arc, on_axis)


def speed_factor(d_obs: ArrayLike, params: Params) -> Array:
    """Eq. 15: mu = 1 when d_obs >= d-bar_min, else d_obs / d-bar_min."""
    d_obs = np.asarray(d_obs, dtype=float)
    return np.where(d_obs >= params.dmin_bar_m, 1.0, d_obs / params.dmin_bar_m)


def eq16(phi_d: ArrayLike, mu: ArrayLike, params: Params) -> tuple[Array, Array]:
    """Eq. 16 as printed, for heading phi_d in [-pi, pi] and speed factor mu.

    The printed branch sets "[-pi/2, -phi_0) n (phi_0, pi/2]" are empty as intersections; they
    are read as unions, the only reading under which the four branches cover [-pi, pi].
    """
    phi, mu = np.asarray(phi_d, dtype=float), np.asarray(mu, dtype=float)
    p0, vm, wm = phi0(params), params.v_max_mps, params.omega_max_radps
    a = np.abs(phi)
    sg = np.sign(phi)
    back = sg * math.pi - phi
    b1 = a <= p0
    b2 = (a > p0) & (a <= math.pi / 2)
    b3 = a >= math.pi - p0
    # np.where evaluates every branch; the infinities of the unselected ones are never used.
    with np.errstate(all="ignore"):
        cot = np.where(np.tan(phi) != 0.0, 1.0 / np.tan(phi), np.inf)
        cot_back = np.where(np.tan(back) != 0.0, 1.0 / np.tan(back), np.inf)
        v = np.where(b1, mu * vm, np.where(b2, mu * wm * np.abs(cot), np.where(b3, -mu * vm, -mu * wm * np.abs(cot_back))))
        w = np.where(b1, mu * vm * np.tan(phi), np.where(b2, mu * wm * sg, np.where(b3, mu * vm * np.tan(back), mu * wm * sg)))
    # |cot| at +-pi/2 is ~6e-17 in floats; the law means exactly 0 there (pure rotation).
    v = np.where(np.isclose(a, math.pi / 2, rtol=0.0, atol=1e-15), 0.0, v)
    return v, w


def law_eq16(xk: ArrayLike, yk: ArrayLike, d_obs: ArrayLike, params: Params) -> tuple[Array, Array]:
    """The paper's law: phi_d from Eq. 13-14, mu from Eq. 15, (v, omega) from Eq. 16."""
    return eq16(arc_heading(xk, yk), speed_factor(d_obs, params), params)


def law_arc(xk: ArrayLike, yk: ArrayLike, d_obs: ArrayLike, params: Params) -> tuple[Array, Array]:
    """Drive the circle of Eq. 13 through (x_k, y_k): omega / v = 1/r exactly, forward when
    x_k >= 0 and backward otherwise, at the largest speed within |v| <= mu v_max and
    |omega| <= mu omega_max. At the origin: (0, 0)."""
    xk, yk = np.asarray(xk, dtype=float), np.asarray(yk, dtype=float)
    kappa = arc_curvature(xk, yk)
    mu = speed_factor(d_obs, params)
    with np.errstate(divide="ignore", over="ignore"):
        s = np.minimum(params.v_max_mps, np.where(kappa != 0.0, params.omega_max_radps / np.abs(kappa), np.inf))
    direction = np.where(xk >= 0.0, 1.0, -1.0)
    at_origin = (xk == 0.0) & (yk == 0.0)
    v = np.where(at_origin, 0.0, direction * mu * s)
    return v, v * kappa


VelocityLaw = Callable[[ArrayLike, ArrayLike, ArrayLike, Params], tuple[Array, Array]]

LAWS: dict[str, VelocityLaw] = {"eq16": law_eq16, "arc": law_arc}


@dataclass(frozen=True)
class DirectionPolicy:
    """A named, configurable rule from (state, goal, region distances) to a steering point."""

    name: str = "sector"
    forward_uses_goal: bool = True  # False: Forward steers straight ahead
    turn_bearing_rad: float | None = None  # None: the side sector's bisector (the sector width)

    def steering_angle(self, state: State, xi_rad: float, params: Params) -> float | None:
        """The body-frame bearing the state steers toward, or None for a stop."""
        w = params.sector_width_rad
        match state:
            case State.Forward:
                return float(np.clip(xi_rad, -w / 2, w / 2)) if self.forward_uses_goal else 0.0
            case State.TurnLeft:
                return w if self.turn_bearing_rad is None else self.turn_bearing_rad
            case State.TurnRight:
                return -w if self.turn_bearing_rad is None else -self.turn_bearing_rad
            case State.Backward:
                return math.pi
        return None

    def steering_point(self, state: State, xi_rad: float, rho_m: float, params: Params) -> tuple[float, float] | None:
        """(x_k, y_k) in the body frame, or None when the state stops the robot."""
        angle = self.steering_angle(state, xi_rad, params)
        if angle is None:
            return None
        reach = params.lookahead_m
        if state is State.Forward and math.isfinite(rho_m):
            reach = min(reach, max(rho_m, 1e-9))
        if angle == math.pi:  # exactly behind: sin(pi) = 1.2e-16 would leave the x-axis
            return -reach, 0.0
        return reach * math.cos(angle), reach * math.sin(angle)

    def command(self, state: State, xi_rad: float, rho_m: float, d_obs_m: float, params: Params, law: str) -> tuple[float, float]:
        """(v, omega) for a state through the named velocity law."""
        point = self.steering_point(state, xi_rad, rho_m, params)
        if point is None or not math.isfinite(d_obs_m):
            return 0.0, 0.0
        v, w = LAWS[law](point[0], point[1], d_obs_m, params)
        return float(v), float(w)


POLICIES = {name: DirectionPolicy(s.name, s.forward_uses_goal, s.turn_bearing_rad) for name, s in STEERING.items()}


def center_distance(d: ArrayLike, params: Params) -> Array:
    """Eq. 5: D_i, the distance from the robot centre to echo point P_i (not clipped), in numpy."""
    k, c = (np.array(v) for v in eq5_constants(params))
    d = np.asarray(d, dtype=float)
    return np.sqrt(d * d + k + 2.0 * d * c)


def clipped_distance(d: ArrayLike, params: Params) -> Array:
    """D_i of Eq. 5 clipped at R_th, as the rules read it; the generated D_i must equal it bit for bit."""
    return np.minimum(center_distance(d, params), params.threshold_m)
