"""EQ-3 to EQ-8 derived from rigid-body geometry: echo points, D_i, sensor poses, goal polar.

Every frame change is built from one homogeneous transform (rotation then translation), so
Eq. 3, 6 and 7 are checked against the same first principle instead of against each other.
"""

from __future__ import annotations

from collections.abc import Callable

import sympy as sp

from proofs.obligation import Obligation, Outcome
from proofs.results import Verdict
from proofs.symbolic.audit import audit
from proofs.symbolic.decide import Deadline, budgeted, conclude, identity, value
from proofs.symbolic.errata import erratum, typeset
from spec import equations as E


def _frame(x: sp.Expr, y: sp.Expr, angle: sp.Expr) -> sp.Matrix:
    """Homogeneous transform of a frame at (x, y) rotated by ``angle``."""
    return sp.Matrix([[sp.cos(angle), -sp.sin(angle), x], [sp.sin(angle), sp.cos(angle), y], [0, 0, 1]])


@budgeted
def check_eq3(dl: Deadline, printed: Callable[..., tuple[sp.Expr, sp.Expr]] = E.eq3) -> Outcome:
    """EQ-3: the echo at range d along the sensor's own x-axis, mapped into the body frame."""
    echo = _frame(E.x_s, E.y_s, E.delta) * sp.Matrix([E.d, 0, 1])
    px, py = printed(E.d, E.x_s, E.y_s, E.delta)
    return conclude(
        [
            ("x_i^p equals the transformed echo", *identity(px, echo[0], dl)),
            ("y_i^p equals the transformed echo", *identity(py, echo[1], dl)),
        ]
    )


@budgeted
def check_eq4(dl: Deadline, printed: Callable[..., sp.Expr] = E.eq4) -> Outcome:
    """EQ-4: D_i^2 is the squared Euclidean distance from the body origin to P_i."""
    xp, yp = sp.symbols("x_p y_p", real=True)
    derived = sp.Point2D(0, 0).distance(sp.Point2D(xp, yp)) ** 2
    steps = [("D_i^2 equals |P_i - origin|^2", *identity(printed(xp, yp), derived, dl))]
    # The text calls D_i the distance from the robot's centre, Sec. 2.1 puts the body origin at the
    # rear-axle midpoint: Eq. 4 measures from the origin, so the two must coincide.
    c = sp.Rational(1, 10)
    point = {xp: sp.Integer(1), yp: sp.Integer(0)}
    from_centre = value(sp.Point2D(c, 0).distance(sp.Point2D(xp, yp)), point)
    found = erratum(
        equation="4",
        printed=typeset(sp.Eq(sp.Symbol("D_i") ** 2, printed(xp, yp))),
        finding="Eq. 4 measures from the body origin, which Sec. 2.1 puts at the rear-axle midpoint, while the text "
        "calls D_i the distance from the robot's centre; they agree only if the axle midpoint is the centre "
        "(navproof's reading: footprint_x_offset_m = 0, supported by R = l_1/2)",
        witness={
            "x_p_m": 1.0,
            "y_p_m": 0.0,
            "centre_x_m": float(c),
            "D_eq4_m": float(value(sp.sqrt(derived), point)),
            "D_from_centre_m": float(from_centre),
        },
        corrected="D_i = |P_i - (c, 0)| with c the centre's offset from the body origin (c = 0 in navproof)",
    )
    return conclude(steps, erratum=found, message="holds as the distance from the body origin, read as the robot's centre")


@budgeted
def check_eq5(dl: Deadline, printed: Callable[..., sp.Expr] = E.eq5) -> Outcome:
    """EQ-5: Eq. 3 substituted into Eq. 4 gives the printed D_i (compared squared, both >= 0)."""
    derived_sq = E.eq4(*E.eq3(E.d, E.x_s, E.y_s, E.delta))
    p = printed(E.d, E.x_s, E.y_s, E.delta)
    return conclude(
        [
            ("D_i^2 from Eq. 3 into Eq. 4 equals the printed radicand", *identity(p**2, derived_sq, dl)),
            ("printed D_i is the non-negative root", *_nonnegative_root(p, dl)),
        ]
    )


def _nonnegative_root(p: sp.Expr, dl: Deadline) -> tuple[Verdict, dict | None]:
    """A distance must be the principal (non-negative) square root of its radicand."""
    dl.check()
    if isinstance(p, sp.Pow) and p.exp == sp.S.Half:
        return Verdict.proved, None
    point = {E.d: sp.Integer(1), E.x_s: sp.Integer(0), E.y_s: sp.Integer(0), E.delta: sp.Integer(0)}
    return (Verdict.refuted, point) if value(p, point).is_negative else (Verdict.unknown, None)


@budgeted
def check_eq6(dl: Deadline, printed: Callable[..., sp.Matrix] = E.eq6) -> Outcome:
    """EQ-6: the printed matrix form equals the body frame composed with the sensor frame."""
    world = _frame(E.X, E.Y, E.theta) * _frame(E.x_s, E.y_s, E.delta)
    Xi, Yi, alpha = printed(E.X, E.Y, E.theta, E.x_s, E.y_s, E.delta)
    return conclude(
        [
            ("X_i is the composed frame's x", *identity(Xi, world[0, 2], dl)),
            ("Y_i is the composed frame's y", *identity(Yi, world[1, 2], dl)),
            ("cos(alpha_i) is the composed rotation's cosine", *identity(sp.cos(alpha), world[0, 0], dl)),
            ("sin(alpha_i) is the composed rotation's sine", *identity(sp.sin(alpha), world[1, 0], dl)),
        ]
    )


@budgeted
def check_eq7(dl: Deadline, printed: Callable[..., tuple[sp.Expr, sp.Expr]] = E.eq7) -> Outcome:
    """EQ-7: the printed world echo point is the body point under the robot's transform, and it is
    the point d_i along alpha_i from the Eq. 6 sensor pose (Eq. 6 and 7 agree)."""
    xp, yp = sp.symbols("x_p y_p", real=True)
    world = _frame(E.X, E.Y, E.theta) * sp.Matrix([xp, yp, 1])
    PX, PY = printed(E.X, E.Y, E.theta, xp, yp)
    Xi, Yi, alpha = E.eq6(E.X, E.Y, E.theta, E.x_s, E.y_s, E.delta)
    QX, QY = printed(E.X, E.Y, E.theta, *E.eq3(E.d, E.x_s, E.y_s, E.delta))
    return conclude(
        [
            ("X_i^p is the transformed body point", *identity(PX, world[0], dl)),
            ("Y_i^p is the transformed body point", *identity(PY, world[1], dl)),
            ("Eq. 6 ray meets Eq. 7 point (X)", *identity(Xi + E.d * sp.cos(alpha), QX, dl)),
            ("Eq. 6 ray meets Eq. 7 point (Y)", *identity(Yi + E.d * sp.sin(alpha), QY, dl)),
        ]
    )


@budgeted
def check_eq8(
    dl: Deadline, printed: Callable[..., tuple[sp.Expr, sp.Expr]] = E.eq8, printed_xi: Callable[..., sp.Expr] = E.xi
) -> Outcome:
    """EQ-8: rho is the distance to F, gamma its world bearing (rho (cos, sin) gamma = F - robot),
    and xi = gamma - theta its bearing in the body frame."""
    rho, gamma = printed(E.X, E.Y, E.X_F, E.Y_F)
    dX, dY = E.X_F - E.X, E.Y_F - E.Y
    # The inverse of the robot's transform: undo the translation, then rotate by -theta.
    body = _frame(0, 0, -E.theta) * sp.Matrix([dX, dY, 1])
    x_b, y_b = body[0], body[1]
    xi = printed_xi(gamma, E.theta)
    steps = [
        ("rho is the distance to F", *identity(rho, sp.Point2D(E.X, E.Y).distance(sp.Point2D(E.X_F, E.Y_F)), dl)),
        ("rho cos(gamma) = X_F - X", *identity(rho * sp.cos(gamma), dX, dl)),
        ("rho sin(gamma) = Y_F - Y", *identity(rho * sp.sin(gamma), dY, dl)),
        ("rho cos(xi) is F's body x", *identity(sp.expand_trig(rho * sp.cos(xi)), x_b, dl)),
        ("rho sin(xi) is F's body y", *identity(sp.expand_trig(rho * sp.sin(xi)), y_b, dl)),
    ]
    g, t = sp.Integer(3), sp.Integer(-3)
    raw = printed_xi(g, t)
    wrapped = sp.atan2(sp.sin(raw), sp.cos(raw))
    found = erratum(
        equation="8 (xi)",
        printed=typeset(sp.Eq(sp.Symbol("xi"), printed_xi(sp.Symbol("gamma"), E.theta))),
        finding="gamma - theta is the goal bearing only modulo 2 pi: it ranges over (-2 pi, 2 pi), and a direction "
        "policy that clamps it to a sector turns the wrong way unless it is wrapped to (-pi, pi]",
        witness={
            "gamma_rad": float(g),
            "theta_rad": float(t),
            "xi_printed_rad": float(raw),
            "xi_wrapped_rad": float(value(wrapped, {})),
        },
        corrected="xi = atan2(sin(gamma - theta), cos(gamma - theta)), in (-pi, pi] (navproof wraps it)",
    )
    return conclude(steps, erratum=found, message="holds with xi read modulo 2 pi")


def audits() -> list[Obligation]:
    """The paper audits of Section 2.2 and Eq. 8."""
    return [
        audit(
            "EQ-3",
            "Eq. 3 places the echo point at range d_i along sensor i's ray, the sensor frame mapped into the body "
            "frame (for all sensor poses and readings).",
            check_eq3,
        ),
        audit("EQ-4", "Eq. 4 is the squared distance from the body origin to the echo point, for all points.", check_eq4),
        audit("EQ-5", "Eq. 5 is what substituting Eq. 3 into Eq. 4 gives, for all sensor poses and readings.", check_eq5),
        audit(
            "EQ-6", "Eq. 6 is the sensor frame composed with the robot's pose (position and ray angle), for all poses.", check_eq6
        ),
        audit(
            "EQ-7",
            "Eq. 7 maps a body point to the world frame, and agrees with walking d_i along the Eq. 6 ray, "
            "for all poses and readings.",
            check_eq7,
        ),
        audit(
            "EQ-8",
            "Eq. 8's rho and gamma are the goal's distance and world bearing, and xi = gamma - theta its body "
            "bearing, for all poses and goals.",
            check_eq8,
        ),
    ]
