"""EQ-12 to EQ-15 derived from the kinematics of Eq. 2 under a constant command (v, omega).

The closed-form path of Eq. 2 from the origin is checked against the ODE once here; the circle
of Eq. 13, the heading of Eq. 14 and the clearance bound (``clearance``) all start from it.
"""

from __future__ import annotations

from collections.abc import Callable

import sympy as sp

from proofs.obligation import Obligation, Outcome
from proofs.results import Verdict
from proofs.symbolic.audit import audit
from proofs.symbolic.decide import (
    Deadline,
    Step,
    budgeted,
    conclude,
    exact,
    identity,
    is_zero,
    limit,
    never,
    settle,
    value,
)
from proofs.symbolic.errata import erratum, typeset
from spec import equations as E
from spec.params import PAPER

v, w, t = sp.symbols("v omega t", real=True)


def path(v: sp.Expr, w: sp.Expr, t: sp.Expr) -> tuple[sp.Expr, sp.Expr, sp.Expr]:
    """Pose (x, y, theta) at time t under constant (v, omega != 0), from the origin heading 0."""
    return v / w * sp.sin(w * t), v / w * (1 - sp.cos(w * t)), w * t


def path_solves_eq2(dl: Deadline) -> list[Step]:
    """Steps showing ``path`` solves Eq. 2 and starts at the origin with heading 0."""
    x, y, th = path(v, w, t)
    return [
        ("x' = v cos(theta)", *identity(sp.diff(x, t), v * sp.cos(th), dl)),
        ("y' = v sin(theta)", *identity(sp.diff(y, t), v * sp.sin(th), dl)),
        ("theta' = omega", *identity(sp.diff(th, t), w, dl)),
        ("starts at the origin heading 0", *identity(sp.Abs(x.subs(t, 0)) + sp.Abs(y.subs(t, 0)) + sp.Abs(th.subs(t, 0)), 0, dl)),
    ]


@budgeted
def check_eq12(dl: Deadline, printed: Callable[..., sp.Expr] = E.eq12) -> Outcome:
    """EQ-12: phi_0 is where Eq. 16's first branch reaches omega_max, and is unit-free."""
    p0 = printed(E.omega_max, E.v_max)
    (switch,) = sp.solve(sp.Eq(E.v_max * sp.tan(E.phi), E.omega_max), E.phi)
    steps = [
        ("phi_0 solves v_max tan(phi) = omega_max", *identity(p0, switch, dl)),
        ("at phi_0 branch 2's v equals v_max", *identity(E.omega_max * sp.cot(p0), E.v_max, dl)),
    ]
    # Changing the length unit by a factor lam scales v_max (m/s -> lam m/s) and leaves omega_max.
    lam = sp.Symbol("lam", positive=True)
    scaled = printed(E.omega_max, lam * E.v_max)
    verdict, point = identity(sp.diff(scaled, lam), 0, dl)
    if verdict is Verdict.refuted:
        point = {E.omega_max: exact(PAPER.omega_max_radps), E.v_max: exact(PAPER.v_max_mps), lam: sp.Integer(100)}
    steps.append(
        (
            "phi_0 does not change with the length unit",
            verdict,
            point
            and {
                "v_max_mps": PAPER.v_max_mps,
                "omega_max_radps": PAPER.omega_max_radps,
                "phi0_rad_m": float(value(scaled, {**point, lam: 1})),
                "v_max_cmps": PAPER.v_max_mps * 100,
                "phi0_rad_cm": float(value(scaled, point)),
            },
        )
    )
    found = None
    if verdict is Verdict.refuted:
        found = erratum(
            equation="12",
            printed=typeset(sp.Eq(E.phi0, p0)),
            finding="omega_max / v_max is a curvature (1/m), not a pure number: phi_0, and with it which branch of "
            "Eq. 16 a heading takes, depends on the length unit; Eq. 16's omega = mu v_max tan(phi_d) "
            "likewise equates a rate with a speed",
            witness=steps[-1][2],
            corrected="switch on curvature, |kappa| <= kappa_0 = omega_max / v_max with "
            "kappa = 2 y_k / (x_k^2 + y_k^2) (navproof's arc law)",
        )
    return conclude(steps, erratum=found)


@budgeted
def check_eq13(dl: Deadline, printed: Callable[..., sp.Expr] = E.eq13) -> Outcome:
    """EQ-13: a constant command drives a circle tangent to the heading; through (x_k, y_k) its
    radius is the printed r."""
    x, y, _ = path(v, w, t)
    steps = path_solves_eq2(dl)
    steps.append(("the path is the circle about (0, v/omega)", *identity(x**2 + (y - v / w) ** 2, (v / w) ** 2, dl)))
    r = sp.Symbol("r", real=True)
    sols = sp.solve(sp.Eq(E.x_k**2 + (E.y_k - r) ** 2, r**2), r)
    steps.append(
        (
            "exactly one circle passes (x_k, y_k)",
            Verdict.proved if len(sols) == 1 else Verdict.refuted,
            None if len(sols) == 1 else {"solutions": len(sols)},
        )
    )
    if len(sols) == 1:
        steps.append(("its radius is the printed r", *identity(printed(E.x_k, E.y_k), sols[0], dl)))
    on_axis = sp.solve(sp.Eq(sp.Integer(1) + (0 - r) ** 2, r**2), r)
    return conclude(
        steps,
        details={
            "y_k = 0": "no finite circle passes (x_k, 0) for x_k != 0 "
            f"({len(on_axis)} solutions): the motion is the straight line omega = 0"
        },
    )


@budgeted
def check_eq14(dl: Deadline, printed: Callable[..., sp.Expr] = E.eq14) -> Outcome:
    """EQ-14: the printed phi_d is the heading on arrival at (x_k, y_k) along the circle of Eq. 13,
    for both signs of y_k, and is defined on the x-axis, which its first case includes."""
    x = sp.Symbol("x_k", real=True)
    steps = []
    for sign, y in (("y_k > 0", sp.Symbol("y_k", positive=True)), ("y_k < 0", sp.Symbol("y_k", negative=True))):
        r = E.eq13(x, y)
        phi = printed(x, y)
        # Along x = r sin(theta), y = r (1 - cos(theta)) the heading theta has these sine and cosine.
        steps.append((f"{sign}: cos(phi_d) = (r - y_k)/r", *identity(sp.cos(phi), (r - y) / r, dl)))
        steps.append((f"{sign}: sin(phi_d) = x_k/r", *identity(sp.sin(phi), x / r, dl)))
        beta = sp.atan2(y, x)
        steps.append((f"{sign}: phi_d is twice the bearing (cos)", *identity(sp.cos(phi), sp.cos(2 * beta), dl)))
        steps.append((f"{sign}: phi_d is twice the bearing (sin)", *identity(sp.sin(phi), sp.sin(2 * beta), dl)))
    axis = []
    for xv in (sp.Integer(-1), sp.Integer(1)):
        dl.check()
        at = printed(xv, sp.Integer(0))
        defined = at.is_real is True and at.is_finite is True
        y = sp.Symbol("y", positive=True)
        lim = [limit(settle(printed(xv, s * y)), y, 0, "+") for s in (1, -1)]
        axis.append(
            {
                "x_k": float(xv),
                "y_k": 0.0,
                "printed": float(value(at, {})) if defined else "nan",
                "limit_from_above": float(lim[0]),
                "limit_from_below": float(lim[1]),
            }
        )
        steps.append(
            (f"defined at (x_k, y_k) = ({xv}, 0)", Verdict.proved if defined else Verdict.refuted, None if defined else axis[-1])
        )
    side = printed(sp.Integer(0), sp.Integer(-1))
    details = {
        "x_axis": axis,
        "x_k = 0, y_k < 0": f"printed {float(value(side, {})):.6g} rad, the arrival heading pi; the same heading (mod 2 pi)",
        "origin": "undefined (r = 0/0); navproof takes 0",
    }
    found = None
    off_axis = [w for n, v, w in steps if v is Verdict.refuted and not n.startswith("defined")]
    on_axis = [w for n, v, w in steps if v is Verdict.refuted and n.startswith("defined")]
    corrected = sp.sstr(sp.Eq(E.phi, E.heading_on_arc(E.x_k, E.y_k))) + " (= Eq. 14 off the x-axis, its limit on it)"
    if off_axis:
        found = erratum(
            equation="14",
            printed=typeset(printed(E.x_k, E.y_k)),
            finding="not the heading swept along the circle of Eq. 13 to (x_k, y_k)",
            witness=off_axis[0],
            corrected=corrected,
        )
    elif on_axis:
        found = erratum(
            equation="14",
            printed=typeset(printed(E.x_k, E.y_k)),
            finding="undefined on the x-axis (r = x_k^2/0), although its first case (y_k >= 0) includes it; its limit "
            "there is 0 for every x_k != 0, points straight behind included (the heading of a straight line), "
            "and everywhere phi_d is the arrival heading, twice the bearing of (x_k, y_k), not the bearing",
            witness=on_axis[0],
            corrected=corrected,
        )
    return conclude(steps, details=details, erratum=found)


@budgeted
def check_eq15(dl: Deadline, printed: Callable[..., sp.Expr] = E.eq15) -> Outcome:
    """EQ-15: mu is 1 from d-bar_min on and proportional to the distance below it, continuously;
    so mu lies in [0, 1] and never decreases."""
    c = sp.Symbol("c", positive=True)
    (slope,) = sp.solve(sp.Eq(c * E.dmin_bar, 1), c)  # proportional below, reaching 1 at the threshold
    steps = mu_steps(dl, printed, slope)
    return conclude(
        steps,
        details={
            "paper": f"d-bar_min = R_th = {PAPER.dmin_bar_m:g} m, so mu = D_min / "
            f"{PAPER.dmin_bar_m:g} < 1 whenever any obstacle is detected"
        },
    )


def mu_steps(
    dl: Deadline, printed: Callable[..., sp.Expr] = E.eq15, slope: sp.Expr | None = None
) -> list[tuple[str, Verdict, dict | None]]:
    """Steps: mu's branches against the derivation, mu in [0, 1], continuity and monotonicity."""
    slope = 1 / E.dmin_bar if slope is None else slope
    u = sp.Symbol("u", nonnegative=True)
    # d_obs = d-bar_min (1 + u) spans [d-bar_min, oo); d_obs = d-bar_min u / (1 + u) spans [0, d-bar_min).
    hi = settle(printed(E.dmin_bar * (1 + u), E.dmin_bar))
    lo = settle(printed(E.dmin_bar * u / (1 + u), E.dmin_bar))
    steps = [
        ("mu = 1 at and beyond d-bar_min", *identity(hi, 1, dl)),
        ("mu proportional to d_obs below it", *identity(lo, slope * E.dmin_bar * u / (1 + u), dl)),
    ]
    uu = sp.Symbol("uu", real=True)
    for name, e in (("beyond", hi), ("below", lo)):
        f = sp.sympify(e).subs(u, uu)
        steps.append((f"mu in [0, 1] {name} the threshold", *never(sp.Or(f < 0, f > 1), uu, sp.Interval(0, sp.oo), dl)))
        steps.append((f"mu non-decreasing {name} the threshold", *never(sp.diff(f, uu) < 0, uu, sp.Interval(0, sp.oo), dl)))
    dl.check()
    jump = sp.limit(lo, u, sp.oo) - hi.subs(u, 0)
    ok = is_zero(jump, dl)
    steps.append(
        (
            "continuous at d-bar_min",
            Verdict.proved if ok else Verdict.refuted,
            None if ok else {"jump": float(value(jump, {E.dmin_bar: 4}))},
        )
    )
    return steps


def audits() -> list[Obligation]:
    """The paper audits of Eq. 12-15."""
    return [
        audit(
            "EQ-12",
            "Eq. 12's phi_0 is the heading at which Eq. 16's first branch reaches omega_max, and an angle that "
            "does not depend on the unit of length (for all v_max, omega_max > 0).",
            check_eq12,
        ),
        audit(
            "EQ-13",
            "A constant (v, omega) under Eq. 2 drives the circle tangent to the heading at the robot, and Eq. 13 "
            "is the radius of the one through (x_k, y_k), for all y_k != 0.",
            check_eq13,
        ),
        audit(
            "EQ-14",
            "Eq. 14's phi_d is the heading swept along the circle of Eq. 13 to (x_k, y_k), for both signs of "
            "y_k and on the x-axis its first case includes.",
            check_eq14,
        ),
        audit(
            "EQ-15",
            "Eq. 15's mu is 1 from d-bar_min on and proportional to d_obs below, continuous, in [0, 1] and "
            "non-decreasing, for all d-bar_min > 0.",
            check_eq15,
        ),
    ]
