"""Eq. 12-16: from a point (x_k, y_k) in the body frame to a velocity command (v, omega).

Two laws, selectable by name: ``eq16`` is the paper's law as printed (its set notation read as
the union it must mean), ``arc`` drives exactly the circle of Eq. 13 through (x_k, y_k).
Every function broadcasts over numpy arrays.

The controller runs the laws as written in ``spec.pipeline`` (generated code); these functions
are the hand-written reference the generated laws are tested against (tests/nav_impl/
test_velocity.py) and what the symbolic checks compare with the paper's equations.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike

from nav_impl.geometry import Array
from spec.derived import phi0
from spec.errors import InputError
from spec.params import Params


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


def velocity_law(name: str) -> VelocityLaw:
    """A velocity law by name."""
    if name not in LAWS:
        raise InputError(f"law={name!r}: expected one of {', '.join(LAWS)}")
    return LAWS[name]
