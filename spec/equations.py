"""The paper's equations 3-16 as printed, as sympy expressions, and navproof's stated readings.

Each ``eqN`` function returns the printed right-hand side for whatever arguments it is given
(symbols, to derive and compare; numbers, to evaluate), so the proofs never retype a formula.
Where the printed form needs a reading to be usable (Eq. 14 on the x-axis, the set notation of
Eq. 16) the reading is a separate, named function; navproof's own arc-following law lives here
too, beside the law it replaces. Symbols carry the assumptions the paper's quantities have.
"""

from __future__ import annotations

from typing import TypeAlias

import sympy as sp

# sympy ships no type information, so its expressions are Any to mypy; the alias names what is meant.
Expr: TypeAlias = sp.Expr

# --- symbols (assumptions = what the paper's quantities are) --------------------------------
d = sp.Symbol("d_i", nonnegative=True)  # raw sonar reading
x_s, y_s = sp.symbols("x_i y_i", real=True)  # sensor position, body frame
delta = sp.Symbol("delta_i", real=True)  # sensor ray angle, body frame
X, Y, theta = sp.symbols("X Y theta", real=True)  # robot pose
X_F, Y_F = sp.symbols("X_F Y_F", real=True)  # goal point F
R = sp.Symbol("R", positive=True)  # radius of the circle containing the robot
D_s = sp.Symbol("D_s", nonnegative=True)  # security distance
v_max = sp.Symbol("v_max", positive=True)
omega_max = sp.Symbol("omega_max", positive=True)
x_k, y_k = sp.symbols("x_k y_k", real=True)  # point the circular motion passes
d_obs = sp.Symbol("dbar_obs", nonnegative=True)  # distance to the closest obstacle
dmin_bar = sp.Symbol("dbar_min", positive=True)  # Eq. 15 threshold
phi = sp.Symbol("phi_d", real=True)  # moving direction
mu = sp.Symbol("mu", nonnegative=True)  # speed factor
phi0 = sp.Symbol("phi_0", positive=True)  # Eq. 12 switching angle


# --- Section 2.2: sonar points, distances and frames ----------------------------------------
def eq3(d: Expr, x: Expr, y: Expr, delta: Expr) -> tuple[Expr, Expr]:
    """Eq. 3: the echo point (x_i^p, y_i^p) in the body frame."""
    return x + d * sp.cos(delta), y + d * sp.sin(delta)


def eq4(xp: Expr, yp: Expr) -> Expr:
    """Eq. 4: D_i^2 as printed (the right-hand side)."""
    return xp**2 + yp**2


def eq5(d: Expr, x: Expr, y: Expr, delta: Expr) -> Expr:
    """Eq. 5: D_i as printed."""
    return sp.sqrt(d**2 + x**2 + y**2 + 2 * d * (x * sp.cos(delta) + y * sp.sin(delta)))


def eq6(X: Expr, Y: Expr, theta: Expr, x: Expr, y: Expr, delta: Expr) -> sp.Matrix:
    """Eq. 6: the sensor pose (X_i, Y_i, alpha_i) in the world frame, as the printed matrix product."""
    rot = sp.Matrix([[sp.cos(theta), -sp.sin(theta), 0], [sp.sin(theta), sp.cos(theta), 0], [0, 0, 1]])
    return sp.Matrix([X, Y, theta]) + rot * sp.Matrix([x, y, delta])


def eq7(X: Expr, Y: Expr, theta: Expr, xp: Expr, yp: Expr) -> tuple[Expr, Expr]:
    """Eq. 7: the echo point (X_i^p, Y_i^p) in the world frame."""
    return X + xp * sp.cos(theta) - yp * sp.sin(theta), Y + xp * sp.sin(theta) + yp * sp.cos(theta)


def eq8(X: Expr, Y: Expr, XF: Expr, YF: Expr) -> tuple[Expr, Expr]:
    """Eq. 8: (rho, gamma), distance and world bearing of the goal F."""
    return sp.sqrt((XF - X) ** 2 + (YF - Y) ** 2), sp.atan2(YF - Y, XF - X)


def xi(gamma: Expr, theta: Expr) -> Expr:
    """Section 3.1: the moving direction in free space, xi = gamma - theta (printed unwrapped)."""
    return gamma - theta


# --- Section 3.1: regions and the forward rectangle ----------------------------------------
#: Eq. 9 as printed: (label of the minimum, sensor indices), line by line. The first line's label
#: is printed "C" (D^C_min) like the second one's.
EQ9_PRINTED: tuple[tuple[str, tuple[int, ...]], ...] = (
    ("C", (0, 1, 2)),
    ("C", (2, 3, 4, 5)),
    ("R", (5, 6, 7)),
    ("min", (0, 1, 2, 3, 4, 5, 6, 7)),
)


def eq10(R: Expr, Ds: Expr, y: Expr, delta: Expr) -> Expr:
    """Eq. 10: d-bar of a left sensor (1 or 2), the reading at which its ray meets y = R + D_s."""
    return (R + Ds - y) / sp.sin(delta)


def eq10_mirror(R: Expr, Ds: Expr, y: Expr, delta: Expr) -> Expr:
    """Eq. 10, the parenthesised form for the mirror sensor (6 or 5) on the right."""
    return (R + Ds + y) / (-sp.sin(delta))


def eq11(dbar: Expr, x: Expr, y: Expr, delta: Expr) -> Expr:
    """Eq. 11: oP-bar, the centre distance of the point at reading d-bar."""
    return sp.sqrt(dbar**2 + x**2 + y**2 + 2 * dbar * (x * sp.cos(delta) + y * sp.sin(delta)))


# --- Section 3.2: velocities --------------------------------------------------------------
def eq12(omega_max: Expr, v_max: Expr) -> Expr:
    """Eq. 12: phi_0 = atan(omega_max / v_max)."""
    return sp.atan(omega_max / v_max)


def eq13(xk: Expr, yk: Expr) -> Expr:
    """Eq. 13: r, the radius of the circle through the origin and (x_k, y_k)."""
    return (xk**2 + yk**2) / (2 * yk)


def eq14(xk: Expr, yk: Expr) -> Expr:
    """Eq. 14: the moving direction phi_d as printed (r from Eq. 13)."""
    r = eq13(xk, yk)
    return sp.Piecewise((sp.atan2(xk, r - yk), yk >= 0), (-sp.atan2(xk, yk - r), True))


def eq15(dobs: Expr, dmin: Expr) -> Expr:
    """Eq. 15: the speed factor mu."""
    return sp.Piecewise((1, dobs >= dmin), (dobs / dmin, True))


def eq16_sets(p0: Expr) -> tuple[sp.Set, sp.Set, sp.Set]:
    """Eq. 16's first three branch sets exactly as printed (the fourth is "otherwise").

    The second and third are printed as intersections; they are kept unevaluated so that the
    printed notation, not a simplification of it, is what gets checked.
    """
    pi = sp.pi
    return (
        sp.Interval(-p0, p0),
        sp.Intersection(sp.Interval.Ropen(-pi / 2, -p0), sp.Interval.Lopen(p0, pi / 2), evaluate=False),
        sp.Intersection(sp.Interval(-pi, -pi + p0), sp.Interval(pi - p0, pi), evaluate=False),
    )


def eq16_commands(phi: Expr, mu: Expr, vmax: Expr, wmax: Expr) -> tuple[tuple[Expr, Expr], ...]:
    """Eq. 16's four (v, omega) branch expressions as printed, in order."""
    back = sp.sign(phi) * sp.pi - phi
    return (
        (mu * vmax, mu * vmax * sp.tan(phi)),
        (mu * wmax * sp.Abs(sp.cot(phi)), mu * wmax * sp.sign(phi)),
        (-mu * vmax, mu * vmax * sp.tan(back)),
        (-mu * wmax * sp.Abs(sp.cot(back)), mu * wmax * sp.sign(phi)),
    )


def eq16(phi: Expr, mu: Expr, vmax: Expr, wmax: Expr, sets: tuple[sp.Set, sp.Set, sp.Set] | None = None) -> tuple[Expr, Expr]:
    """Eq. 16 as a pair of Piecewise (v, omega) over the given branch sets (default: as printed)."""
    sets = eq16_sets(eq12(wmax, vmax)) if sets is None else sets
    conds = [s.as_relational(phi) for s in sets] + [sp.true]
    cmds = eq16_commands(phi, mu, vmax, wmax)
    return (sp.Piecewise(*[(c[0], k) for c, k in zip(cmds, conds)]), sp.Piecewise(*[(c[1], k) for c, k in zip(cmds, conds)]))


# --- navproof's readings and corrections (stated, so the report can list them) ----------------
def eq14_navproof(xk: Expr, yk: Expr) -> Expr:
    """Eq. 14 as navproof's implementation reads it: printed off the x-axis; on it 0 ahead (and at
    the origin) and pi straight behind (the paper's "phi_d = pi is straight backward")."""
    on_axis = sp.Piecewise((sp.pi, xk < 0), (0, True))
    if sp.sympify(yk).is_zero:  # Eq. 14 itself cannot even be formed there (r = x_k^2 / 0)
        return on_axis
    return sp.Piecewise((eq14(xk, yk), sp.Ne(yk, 0)), (on_axis, True))


def heading_on_arc(xk: Expr, yk: Expr) -> Expr:
    """The heading on arrival at (x_k, y_k) along the circle of Eq. 13, twice the bearing of the
    point, in (-pi, pi]: navproof's corrected Eq. 14 (defined on the x-axis too, origin excluded)."""
    return sp.atan2(2 * xk * yk, xk**2 - yk**2)


def eq16_sets_union(p0: Expr) -> tuple[sp.Set, sp.Set, sp.Set]:
    """Eq. 16's branch sets with the printed intersections read as the unions they must mean."""
    pi = sp.pi
    return (
        sp.Interval(-p0, p0),
        sp.Union(sp.Interval.Ropen(-pi / 2, -p0), sp.Interval.Lopen(p0, pi / 2)),
        sp.Union(sp.Interval(-pi, -pi + p0), sp.Interval(pi - p0, pi)),
    )


def arc_curvature(xk: Expr, yk: Expr) -> Expr:
    """1/r of Eq. 13, 2 y_k / (x_k^2 + y_k^2), taken as 0 at the origin."""
    n2 = xk**2 + yk**2
    return sp.Piecewise((0, sp.Eq(n2, 0)), (2 * yk / n2, True))


def arc_command(kappa: Expr, sigma: Expr, mu: Expr, vmax: Expr, wmax: Expr) -> tuple[Expr, Expr]:
    """navproof's arc law for curvature kappa and direction sigma (+1 forward, -1 backward): the
    largest speed with |v| <= mu v_max and |omega| <= mu omega_max on omega = v kappa."""
    v = sp.Piecewise((sigma * mu * vmax, sp.Abs(kappa) * vmax <= wmax), (sigma * mu * wmax / sp.Abs(kappa), True))
    return v, v * kappa


def arc_law(xk: Expr, yk: Expr, mu: Expr, vmax: Expr, wmax: Expr) -> tuple[Expr, Expr]:
    """navproof's arc law for a point: drive the circle of Eq. 13 through (x_k, y_k), forward when
    x_k >= 0 and backward otherwise; (0, 0) at the origin."""
    sigma = sp.Piecewise((1, xk >= 0), (-1, True))
    v, w = arc_command(arc_curvature(xk, yk), sigma, mu, vmax, wmax)
    at_origin = sp.And(sp.Eq(xk, 0), sp.Eq(yk, 0))
    return sp.Piecewise((0, at_origin), (v, True)), sp.Piecewise((0, at_origin), (w, True))
