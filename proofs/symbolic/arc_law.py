"""ARC-*: the EQ-16 obligations for navproof's arc-following law (``spec.equations.arc_law``).

The law is cut into six pieces by direction (sigma = +1 for x_k >= 0, -1 otherwise) and regime
(speed-limited for |u| <= 1, turn-limited beyond, with u = kappa / kappa_0); direction and the
arc property are proved over every sign case of (x_k, y_k) with sympy's assumptions.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from functools import partial

import numpy as np
import sympy as sp

from nav_impl.compile import CompiledPipeline
from nav_impl.controller import compiled_pipeline
from proofs.obligation import Obligation, Outcome
from proofs.results import Verdict
from proofs.symbolic.decide import Deadline, Step, budgeted, conclude, exact, identity, never, settle, value
from proofs.symbolic.motion import mu_steps, path
from proofs.symbolic.pieces import Piece, continuous_inside, k0, meet, within_unit
from spec import equations as E
from spec.configs import Selected
from spec.params import CORRECTED, Params
from spec.rules import State

_mu = sp.Symbol("mu", positive=True)
_u = {"unit": sp.Symbol("u", real=True), "above": sp.Symbol("u", positive=True), "below": sp.Symbol("u", negative=True)}
_domains = {"unit": sp.Interval(-1, 1), "above": sp.Interval.open(1, sp.oo), "below": sp.Interval.open(-sp.oo, -1)}
Law = Callable[..., tuple[sp.Expr, sp.Expr]]


def pieces(k: sp.Expr = k0, command: Law = E.arc_command) -> list[Piece]:
    """The arc law on its six pieces, for kappa_0 = k."""
    out = []
    for sigma, way in ((1, "forward"), (-1, "backward")):
        for part, regime, b in (
            ("unit", "|kappa| <= kappa_0", 0),
            ("above", "kappa > kappa_0", 1),
            ("below", "kappa < -kappa_0", 1),
        ):
            u = _u[part]
            v, w = command(k * u, sigma, _mu, E.v_max, k * E.v_max)
            vb = v.args[b].expr if isinstance(v, sp.Piecewise) else v
            wb = vb * k * u if isinstance(v, sp.Piecewise) else w
            out.append(
                Piece(
                    f"{way}, {regime}",
                    b,
                    u,
                    _domains[part],
                    u,
                    sp.simplify(vb / (_mu * E.v_max)),
                    sp.simplify(wb / (_mu * k * E.v_max)),
                )
            )
    return out


@budgeted
def check_partition(dl: Deadline, k: sp.Expr = k0, command: Law = E.arc_command) -> Outcome:
    """ARC-PARTITION: sigma's cases and the regime cases each partition the reals, and each
    regime's condition holds exactly on its pieces' intervals."""
    u = sp.Symbol("u", real=True)
    v, _ = command(k * u, 1, _mu, E.v_max, k * E.v_max)
    cond = v.args[0].cond if isinstance(v, sp.Piecewise) else sp.true
    steps: list[Step] = []
    for part in ("unit", "above", "below"):
        dom = _domains[part]
        wants = part == "unit"
        verdict, at = never(sp.Not(cond) if wants else cond, u, dom, dl)
        steps.append(
            (f"speed-limited branch {'holds' if wants else 'fails'} on {dom}", verdict, None if at is None else {"u": at})
        )
    doms = list(_domains.values())
    steps.append(
        (
            "regime intervals cover the reals",
            Verdict.proved if sp.Union(*doms) == sp.S.Reals else Verdict.refuted,
            None if sp.Union(*doms) == sp.S.Reals else {"gap": 0.0},
        )
    )
    disjoint = all(sp.Intersection(a, b) is sp.S.EmptySet for i, a in enumerate(doms) for b in doms[i + 1 :])
    steps.append(
        ("regime intervals are disjoint", Verdict.proved if disjoint else Verdict.refuted, None if disjoint else {"overlap": 1.0})
    )
    x = sp.Symbol("x_k", real=True)
    ahead = sp.solveset(x >= 0, x, sp.S.Reals)
    split = sp.Union(ahead, sp.Complement(sp.S.Reals, ahead)) == sp.S.Reals
    steps.append(
        (
            "forward (x_k >= 0) and backward (x_k < 0) cover the reals",
            Verdict.proved if split else Verdict.refuted,
            None if split else {"x_k": 0.0},
        )
    )
    return conclude(steps, details={"origin": "its own case: (v, omega) = (0, 0)"})


@budgeted
def check_bounds(dl: Deadline, k: sp.Expr = k0, law: Sequence[Piece] | None = None) -> Outcome:
    """ARC-BOUNDS: |v| <= mu v_max and |omega| <= mu omega_max on every piece, mu in [0, 1]."""
    ps = pieces(k) if law is None else law
    steps = [s for p in ps for s in within_unit(p, dl)]
    steps += [s for s in mu_steps(dl) if "[0, 1]" in s[0]]
    return conclude(steps)


_CASES: tuple[tuple[str, sp.Expr, sp.Expr], ...] = (
    ("x_k > 0, y_k > 0", sp.Symbol("x", positive=True), sp.Symbol("y", positive=True)),
    ("x_k > 0, y_k < 0", sp.Symbol("x", positive=True), sp.Symbol("y", negative=True)),
    ("x_k < 0, y_k > 0", sp.Symbol("x", negative=True), sp.Symbol("y", positive=True)),
    ("x_k < 0, y_k < 0", sp.Symbol("x", negative=True), sp.Symbol("y", negative=True)),
    ("x_k > 0, y_k = 0", sp.Symbol("x", positive=True), sp.Integer(0)),
    ("x_k < 0, y_k = 0", sp.Symbol("x", negative=True), sp.Integer(0)),
    ("x_k = 0, y_k > 0", sp.Integer(0), sp.Symbol("y", positive=True)),
    ("x_k = 0, y_k < 0", sp.Integer(0), sp.Symbol("y", negative=True)),
)


def _regimes(law: Law, x: sp.Expr, y: sp.Expr) -> list[tuple[sp.Expr, sp.Expr]]:
    """The law's (v, omega) at a symbolic point, one pair per regime its assumptions leave open."""
    v, w = (sp.piecewise_fold(settle(e)) for e in law(x, y, _mu, E.v_max, E.omega_max))
    vs = [a.expr for a in v.args] if isinstance(v, sp.Piecewise) else [v]
    ws = [a.expr for a in w.args] if isinstance(w, sp.Piecewise) else [w] * len(vs)
    assert len(vs) == len(ws), (v, w)
    return list(zip(vs, ws))


def _sign_steps(name: str, want: sp.Expr, got: sp.Expr, dl: Deadline) -> Step:
    same = sp.simplify(want - got) == 0
    decided = want.is_number and got.is_number
    return (
        name,
        Verdict.proved if same else Verdict.refuted if decided else Verdict.unknown,
        None if same or not decided else {"want_sign": float(want), "got_sign": float(got)},
    )


@budgeted
def check_direction(dl: Deadline, law: Law = E.arc_law) -> Outcome:
    """ARC-DIRECTION: v x_k >= 0 (toward the point's half-plane) and omega turns the direction of
    travel toward the point's bearing, in every sign case and regime."""
    steps: list[Step] = []
    for case, x, y in _CASES:
        for n, (v, w) in enumerate(_regimes(law, x, y)):
            dl.check()
            ahead = sp.sign(sp.simplify(v * x))
            steps.append(
                (
                    f"{case}, regime {n + 1}: v x_k >= 0",
                    Verdict.proved if ahead in (0, 1) else Verdict.refuted if ahead == -1 else Verdict.unknown,
                    {"x_k": float(sp.sign(x)), "y_k": float(sp.sign(y))} if ahead == -1 else None,
                )
            )
            travel = sp.pi if sp.sign(v) == -1 else 0
            want = sp.sign(sp.simplify(sp.sin(sp.atan2(y, x) - travel)))
            steps.append(
                _sign_steps(f"{case}, regime {n + 1}: omega turns toward the bearing", want, sp.sign(sp.simplify(w)), dl)
            )
    return conclude(steps)


@budgeted
def check_arc(dl: Deadline, law: Law = E.arc_law) -> Outcome:
    """ARC-ARC: the constant command lies on the circle of Eq. 13 through (x_k, y_k), i.e.
    omega (x_k^2 + y_k^2) = 2 v y_k, and reaches the point within half a turn (v x_k > 0, or the
    half circle when x_k = 0)."""
    t, v_, w_ = sp.symbols("t v omega", real=True)
    px, _, th = path(v_, w_, t)
    # Along the path sin(omega t) = x omega / v: the sweep to (x_k, y_k) is in [0, pi] (omega > 0)
    # or [-pi, 0] (omega < 0) exactly when x_k / v >= 0, so v x_k >= 0 means "within half a turn".
    steps: list[Step] = [("sweep: sin(omega t) = x omega / v", *identity(sp.sin(th), px * w_ / v_, dl))]
    for case, x, y in _CASES:
        for n, (v, w) in enumerate(_regimes(law, x, y)):
            dl.check()
            steps.append((f"{case}, regime {n + 1}: on the circle", *identity(w * (x**2 + y**2), 2 * v * y, dl)))
            reach = sp.sign(sp.simplify(v * x)) if x != 0 else sp.sign(sp.simplify(v)) ** 2
            steps.append(
                (
                    f"{case}, regime {n + 1}: reached within half a turn",
                    Verdict.proved if reach == 1 else Verdict.refuted if reach.is_number else Verdict.unknown,
                    {"x_k": float(sp.sign(x)), "y_k": float(sp.sign(y))} if reach.is_number and reach != 1 else None,
                )
            )
    return conclude(steps)


def _program(params: Params, law: str, policy: str) -> CompiledPipeline:
    """The decision the controller runs (its steering points do not depend on the variant)."""
    return compiled_pipeline("corrected", params, law, policy)


def _policy_avoids_lateral_line(params: Params, policy_name: str, program: Callable[..., CompiledPipeline]) -> Step:
    """Every steering bearing of the policy stays at least ``sector_tol_rad`` away from +-pi/2, so
    that no rounding puts a steering point on the jump at x_k = 0 (decided exactly)."""
    margin = exact(max(params.sector_tol_rad, 1e-9))
    # The bearings of the steering points the compiled pipeline (the code that runs) computes.
    c = program(params, "arc", policy_name)
    xi = np.array([-10.0, 0.0, 10.0])
    probe = c.probe(np.ones((len(xi), len(params.sensors))), xi=xi)
    angles = [
        math.atan2(float(probe.values[f"y_k[{s.value}]"][j]), float(probe.values[f"x_k[{s.value}]"][j]))
        for s in (State.Forward, State.TurnLeft, State.TurnRight, State.Backward)
        for j in range(len(xi))
    ]
    near = [a for a in angles if a is not None and bool(abs(abs(exact(a)) - sp.pi / 2) < margin)]
    ok = not near
    return (
        f"{policy_name} policy keeps its bearings {float(margin):g} rad off x_k = 0",
        Verdict.proved if ok else Verdict.refuted,
        None if ok else {"bearing_rad": float(near[0]), "sector_width_rad": params.sector_width_rad},
    )


@budgeted
def check_continuity(
    dl: Deadline,
    k: sp.Expr = k0,
    params: Params = CORRECTED,
    policy_name: str = "sector",
    program: Callable[..., CompiledPipeline] = _program,
) -> Outcome:
    """ARC-CONTINUITY: continuous inside each piece and across |kappa| = kappa_0; the forward /
    backward switch at x_k = 0 is a jump the configuration's policy (as compiled: ``program``
    gives the decision from (params, law, policy)) never reaches."""
    P = {p.label: p for p in pieces(k)}
    steps = [continuous_inside(p, dl) for p in P.values()]
    for way in ("forward", "backward"):
        steps.append(
            meet(
                f"{way}: at kappa = kappa_0",
                [(P[f"{way}, |kappa| <= kappa_0"], 1, "-"), (P[f"{way}, kappa > kappa_0"], 1, "+")],
                dl,
            )
        )
        steps.append(
            meet(
                f"{way}: at kappa = -kappa_0",
                [(P[f"{way}, |kappa| <= kappa_0"], -1, "+"), (P[f"{way}, kappa < -kappa_0"], -1, "-")],
                dl,
            )
        )
    steps.append(_policy_avoids_lateral_line(params, policy_name, program))
    n = {E.v_max: exact(params.v_max_mps), E.omega_max: exact(params.omega_max_radps)}
    ahead = [value(e.subs(n), {}) for e in E.arc_law(sp.Integer(0), sp.Integer(1), 1, E.v_max, E.omega_max)]
    behind = [value(e.subs(n), {}) for e in E.arc_law(-sp.Rational(1, 10**9), sp.Integer(1), 1, E.v_max, E.omega_max)]
    return conclude(
        steps,
        details={
            "jump_at_x_k_0": {
                "x_k": 0.0,
                "y_k": 1.0,
                "v_mps": float(ahead[0]),
                "omega_radps": float(ahead[1]),
                "v_just_behind_mps": float(behind[0]),
                "omega_just_behind_radps": float(behind[1]),
            }
        },
    )


STATEMENTS = {
    "ARC-PARTITION": "navproof's arc law (spec.pipeline, compiled) splits its inputs into forward/backward "
    "(sign of x_k) and speed-/turn-limited (|kappa| vs omega_max/v_max) cases that cover the plane "
    "without overlap{where}.",
    "ARC-BOUNDS": "navproof's arc law keeps |v| <= v_max and |omega| <= omega_max in every case (EQ-16-BOUNDS for the "
    "arc law){where}.",
    "ARC-DIRECTION": "navproof's arc law moves toward its steering point (v x_k >= 0) and turns its direction of travel "
    "toward the point's bearing (EQ-16-DIRECTION for the arc law){where}.",
    "ARC-CONTINUITY": "navproof's arc law is continuous in (x_k, y_k) across its speed/turn switch and the x-axis, "
    "jumping only on the line x_k = 0, from which the configuration's direction policy keeps its "
    "steering bearings away (EQ-16-CONTINUITY for the arc law){where}.",
    "ARC-ARC": "navproof's arc law's constant command drives the circle of Eq. 13 through (x_k, y_k) and reaches the "
    "point within half a turn (EQ-16-ARC for the arc law){where}.",
}


def requirements(sel: Selected) -> list[Obligation]:
    """The arc law's obligations for a configuration that runs it, at its parameters."""
    p = sel.config.params
    k = exact(p.omega_max_radps) / exact(p.v_max_mps)
    checks: dict[str, Callable[[float], Outcome]] = {
        "ARC-PARTITION": partial(check_partition, k=k),
        "ARC-BOUNDS": partial(check_bounds, k=k),
        "ARC-DIRECTION": check_direction,
        "ARC-CONTINUITY": partial(check_continuity, k=k, params=p, policy_name=sel.config.policy),
        "ARC-ARC": check_arc,
    }
    where = f" (for all parameters; checked at {sel.config.name}'s)"
    return [
        Obligation(i, "symbolic", STATEMENTS[i].format(where=where), sel.role, sel.config.name, checks[i], stage="velocity law")
        for i in checks
    ]
