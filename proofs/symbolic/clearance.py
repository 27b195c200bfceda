"""GEOM-FOOTPRINT and STEP-CLEARANCE: does the circle R hold the robot, and is one period safe?

The footprint is the l_1 x l_2 rectangle of ``Params`` (x in [-l_1/2, l_1/2] + offset, y in
[-l_2/2, l_2/2]). One control period moves it along Eq. 2 under a constant command; because it
rotates as well as translates, a corner can swing out to the half-diagonal from the centre,
which is why the condition involves the footprint's farthest corner and not only R.
"""

from __future__ import annotations

from collections.abc import Callable

import sympy as sp

from proofs.obligation import Obligation, Outcome
from proofs.results import Verdict
from proofs.symbolic.decide import Deadline, Step, budgeted, conclude, exact, identity, value
from proofs.symbolic.errata import code, erratum
from proofs.symbolic.motion import path, path_solves_eq2
from spec.configs import Selected
from spec.params import Params

_phi = sp.Symbol("phi", real=True)


def corners(params: Params) -> list[tuple[sp.Rational, sp.Rational]]:
    """The footprint's four corners in the body frame, exactly."""
    half_l, half_w, off = exact(params.length_m) / 2, exact(params.width_m) / 2, exact(params.footprint_x_offset_m)
    return [(off + sx * half_l, sy * half_w) for sx in (1, -1) for sy in (1, -1)]


def farthest_corner(params: Params) -> tuple[tuple[sp.Rational, sp.Rational], sp.Expr]:
    """The corner farthest from the body origin and its distance (the footprint's reach)."""
    far = max(corners(params), key=lambda c: c[0] ** 2 + c[1] ** 2)
    return far, sp.sqrt(far[0] ** 2 + far[1] ** 2)


def _farthest_is_a_corner(dl: Deadline) -> Step:
    """|p|^2 is convex (positive definite Hessian), so its maximum on a rectangle is at a corner."""
    x, y = sp.symbols("x y", real=True)
    dl.check()
    eig = sp.hessian(x**2 + y**2, (x, y)).eigenvals()
    ok = all(e.is_positive for e in eig)
    return ("|p|^2 is convex, so the farthest footprint point is a corner", Verdict.proved if ok else Verdict.unknown, None)


@budgeted
def check_footprint(dl: Deadline, params: Params, paper: bool = True) -> Outcome:
    """GEOM-FOOTPRINT: every footprint corner lies within R of the body origin."""
    (a, h), reach = farthest_corner(params)
    R, Ds = exact(params.robot_radius_m), exact(params.security_distance_m)
    inside = bool(reach <= R)
    witness = {
        "corner_x_m": float(a),
        "corner_y_m": float(h),
        "corner_distance_m": float(value(reach, {})),
        "R_m": params.robot_radius_m,
        "zone_m": float(R + Ds),
        "zone_margin_m": float(value(R + Ds - reach, {})),
    }
    steps = [
        _farthest_is_a_corner(dl),
        ("the farthest corner is within R", Verdict.proved if inside else Verdict.refuted, None if inside else witness),
        (
            "the security zone R + D_s covers the footprint",
            Verdict.proved if bool(reach <= R + Ds) else Verdict.refuted,
            None if bool(reach <= R + Ds) else witness,
        ),
    ]
    diagonal = 2 * sp.sqrt((exact(params.length_m) / 2) ** 2 + (exact(params.width_m) / 2) ** 2)
    found = None
    if not inside:
        found = erratum(
            equation="Sec. 3.1 (R)" if paper else "parameters (R)",
            printed=f"R = {params.robot_radius_m:g} m, the radius of the minimum circle that contains the robot",
            finding=f"the {params.length_m:g} x {params.width_m:g} m footprint's corner ({float(a):g}, {float(h):g}) lies "
            f"{float(value(reach, {})):.4f} m from the centre, {float(value(reach - R, {})):.4f} m outside R; no "
            f"circle of radius R holds it (diagonal {float(value(diagonal, {})):.4f} m > 2R); the security "
            f"zone R + D_s still covers it, by {witness['zone_margin_m']:.4f} m",
            witness=witness,
            corrected=code(
                f"R >= sqrt((l_1/2 + |offset|)^2 + (l_2/2)^2) = {float(value(reach, {})):.4f} m "
                "(navproof's corrected configuration: R = 0.30 m)"
            ),
        )
    return conclude(
        steps,
        erratum=found,
        details={
            "margin_m": float(value(R - reach, {})),
            "zone_margin_m": witness["zone_margin_m"],
            "half_diagonal_m": float(value(diagonal / 2, {})),
        },
    )


def swept_distance_sq(a: sp.Expr, h: sp.Expr, s: sp.Expr, phi: sp.Expr) -> sp.Expr:
    """|p|^2 for the body point (a, h) after arc length s and turn phi (!= 0) of one constant command."""
    return a**2 + h**2 + (s / phi) ** 2 * (2 - 2 * sp.cos(phi)) + 2 * (s / phi) * (a * sp.sin(phi) - h * (1 - sp.cos(phi)))


def _derivation(dl: Deadline) -> list[Step]:
    """The swept distance from Eq. 2's path, and the two lemmas that bound it."""
    a, h, v, w, t = sp.symbols("a h v omega t", real=True)
    cx, cy, th = path(v, w, t)
    px, py = cx + sp.cos(th) * a - sp.sin(th) * h, cy + sp.sin(th) * a + sp.cos(th) * h
    steps = path_solves_eq2(dl)
    steps.append(
        ("|p(t)|^2 of a body point under a constant command", *identity(px**2 + py**2, swept_distance_sq(a, h, v * t, w * t), dl))
    )
    # L1: 1 - cos(phi) <= phi^2/2 and L2: |sin(phi)| <= |phi|. Both sides agree at 0 with their first
    # derivatives, and the second derivatives (1 - cos, 1 + cos) are never negative; both are even.
    for name, e in (
        ("lemma L1: (phi^2/2 - 1 + cos(phi))'' = 1 - cos(phi) >= 0", _phi**2 / 2 - 1 + sp.cos(_phi)),
        ("lemma L2: (phi - sin(phi))' = 1 - cos(phi) >= 0", _phi - sp.sin(_phi)),
        ("lemma L2: (phi + sin(phi))' = 1 + cos(phi) >= 0", _phi + sp.sin(_phi)),
    ):
        dl.check()
        order = 2 if "''" in name else 1
        at0 = all(sp.diff(e, _phi, n).subs(_phi, 0) == 0 for n in range(order))
        empty = sp.solveset(sp.diff(e, _phi, order) < 0, _phi, sp.S.Reals) is sp.S.EmptySet
        steps.append((name, Verdict.proved if at0 and empty else Verdict.unknown, None))
    return steps


def reach_bound_sq(params: Params, v_max: sp.Expr | None = None) -> sp.Expr:
    """rho^2 + S^2 + 2 S (|a| + |h| Phi/2), S = v_max T, Phi = omega_max T: by L1 and L2 an upper
    bound of |p|^2 over the footprint for one period (exact)."""
    (a, h), _ = farthest_corner(params)
    T = exact(params.period_s)
    S = (exact(params.v_max_mps) if v_max is None else v_max) * T
    Phi = exact(params.omega_max_radps) * T
    return a**2 + h**2 + S**2 + 2 * S * (abs(a) + abs(h) * Phi / 2)


def worst_swept(params: Params, v_max: sp.Expr | None = None) -> tuple[sp.Expr, dict[str, float]]:
    """The largest |p| over corners and extreme constant commands of one period (a real motion)."""
    T = exact(params.period_s)
    vm = exact(params.v_max_mps) if v_max is None else v_max
    S, Phi = vm * T, exact(params.omega_max_radps) * T
    best: tuple[sp.Expr, dict[str, float]] | None = None
    for a, h in corners(params):
        for s in (S, -S):
            for phi in (Phi, -Phi):
                d = value(sp.sqrt(swept_distance_sq(a, h, s, phi)), {})
                if best is None or d > best[0]:
                    cx, cy, th = path(s / T, phi / T, T)
                    px, py = cx + sp.cos(th) * a - sp.sin(th) * h, cy + sp.sin(th) * a + sp.cos(th) * h
                    best = (
                        d,
                        {
                            "v_mps": float(s / T),
                            "omega_radps": float(phi / T),
                            "t_s": float(T),
                            "corner_x_m": float(a),
                            "corner_y_m": float(h),
                            "reached_x_m": float(value(px, {})),
                            "reached_y_m": float(value(py, {})),
                            "reach_m": float(d),
                        },
                    )
    assert best is not None
    return best


@budgeted
def check_step(dl: Deadline, params: Params, paper: bool = True) -> Outcome:
    """STEP-CLEARANCE: from D_min >= R + D_s, one period cannot reach an echo point."""
    steps = _derivation(dl)
    zone = exact(params.robot_radius_m) + exact(params.security_distance_m)
    bound = reach_bound_sq(params)
    holds = bool(bound < zone**2)
    steps.append(("bound: rho^2 + S^2 + 2 S (|a| + |h| Phi/2) < (R + D_s)^2", Verdict.proved if holds else Verdict.unknown, None))
    worst, motion = worst_swept(params)
    details: dict[str, object] = {
        "reach_bound_m": float(value(sp.sqrt(bound), {})),
        "zone_m": float(zone),
        "worst_tested_motion": motion,
        "margin_m": float(value(zone - sp.sqrt(bound), {})),
        "condition": "sqrt(rho^2 + (v_max T)^2 + 2 v_max T (|a| + |h| omega_max T / 2)) < R + D_s, (a, h) the farthest corner",
    }
    _, rho = farthest_corner(params)
    T = exact(params.period_s)
    disc = rho + exact(params.v_max_mps) * T
    details["disc_condition"] = {
        "rho_plus_vT_m": float(value(disc, {})),
        "holds": bool(disc < zone),
        "note": "rho + v_max T < R + D_s needs no omega bound (any turning within the period)",
    }
    S = sp.Symbol("S", positive=True)
    (a, h), _ = farthest_corner(params)
    Phi = exact(params.omega_max_radps) * T
    roots = [r for r in sp.solve(sp.Eq(a**2 + h**2 + S**2 + 2 * S * (abs(a) + abs(h) * Phi / 2), zone**2), S) if r.is_positive]
    v_limit = float(value(roots[0] / T, {})) if roots else 0.0
    details["v_max_limit_mps"] = v_limit
    if not holds and worst >= zone:
        steps.append(("no tested motion reaches R + D_s", Verdict.refuted, {**motion, "zone_m": float(zone)}))
    found = None
    if paper:
        alt = exact(params.omega_max_radps)  # the OCR line reads "v_max = 0.523 rad/s, respectively"
        alt_reach, alt_motion = worst_swept(params, alt)
        witness = {
            "v_max_mps": params.v_max_mps,
            "reach_bound_m": details["reach_bound_m"],
            "zone_m": float(zone),
            "v_max_limit_mps": v_limit,
            "v_max_alt_mps": float(alt),
            "reach_at_alt_m": float(alt_reach),
        }
        verdict_word = "holds" if holds else "fails"
        found = erratum(
            equation="Sec. 4.1 (v_max)",
            printed="The maximum translational and rotational velocities were set to v_max = 0.523 rad/s, respectively",
            finding=f"v_max is lost from the text; one period {verdict_word} at navproof's reading v_max = "
            f"{params.v_max_mps:g} m/s (reach {details['reach_bound_m']:.4f} m vs R + D_s = {float(zone):g} m) "
            f"and holds for every v_max <= {v_limit:.4f} m/s, but at v_max = {float(alt):g} m/s (the other "
            f"reading) a corner reaches {float(alt_reach):.4f} m",
            witness=witness,
            corrected=f"state v_max <= {v_limit:.4f} m/s, or enlarge D_s so that the condition holds",
        )
    elif any(v is Verdict.refuted for _, v, _ in steps):
        found = erratum(
            equation="parameters (v_max, period, R, D_s)",
            printed=f"v_max = {params.v_max_mps:g} m/s, T = {params.period_s:g} s, R + D_s = {float(zone):g} m",
            finding=f"a corner of the footprint reaches {motion['reach_m']:.4f} m within one period",
            witness={**motion, "zone_m": float(zone)},
            corrected=f"v_max <= {v_limit:.4f} m/s at these R, D_s and footprint",
        )
    return conclude(steps, details=details, erratum=found)


def requirements(sel: Selected) -> list[Obligation]:
    """GEOM-FOOTPRINT and STEP-CLEARANCE for one configuration at its parameters."""
    p, paper = sel.config.params, not sel.config.ours

    def ob(id_: str, statement: str, check: Callable[[float], Outcome]) -> Obligation:
        return Obligation(id_, "symbolic", statement, sel.role, sel.config.name, check, stage="configuration")

    where = f" at {sel.config.name}'s parameters"
    return [
        ob(
            "GEOM-FOOTPRINT",
            "The circle of radius R about the robot's centre encloses its l_1 x l_2 footprint (and the "
            f"security zone R + D_s covers it){where}.",
            lambda b: check_footprint(b, params=p, paper=paper),
        ),
        ob(
            "STEP-CLEARANCE",
            "One control period of constant (v, omega) within |v| <= v_max, |omega| <= omega_max, "
            "starting with every detected echo point at least R + D_s from the centre, cannot bring "
            f"any point of the translating and rotating footprint onto an echo point{where}.",
            lambda b: check_step(b, params=p, paper=paper),
        ),
    ]
