"""EQ-16-*: Eq. 16's branch sets, bounds, direction, continuity, and whether it drives the circle.

Claims are proved for every kappa_0 = omega_max / v_max > 0 (phi_0 = atan(kappa_0)) on pieces of
the heading range (see ``pieces``); witnesses are computed at a configuration's parameters.
Eq. 16 is studied as meant (its intersections read as unions); what the printed intersections
would do is computed beside it and becomes the erratum.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable, Mapping, Sequence
from functools import partial
from typing import Any

import mpmath
import sympy as sp

from proofs.obligation import Obligation, Outcome
from proofs.records import Erratum
from proofs.results import Verdict
from proofs.symbolic.decide import DIGITS, Deadline, Step, budgeted, conclude, exact, identity, is_zero, never, value
from proofs.symbolic.errata import code, erratum, typeset
from proofs.symbolic.motion import mu_steps
from proofs.symbolic.pieces import (
    Piece,
    atan_reciprocal_lemma,
    continuous_inside,
    covers,
    k0,
    meet,
    within_unit,
)
from spec import equations as E
from spec.configs import Selected
from spec.params import PAPER, Params

_mu = sp.Symbol("mu", positive=True)
_s, _sp, _sn = sp.Symbol("s", real=True), sp.Symbol("s", positive=True), sp.Symbol("s", negative=True)
SetsFn = Callable[[sp.Expr], tuple[sp.Set, sp.Set, sp.Set]]


@functools.lru_cache(maxsize=8)
def pieces(k: sp.Expr = k0, commands: Callable[..., tuple] = E.eq16_commands) -> tuple[Piece, ...]:
    """Eq. 16 (as meant) on eleven pieces covering [-pi, pi], for kappa_0 = k."""
    cmds = commands(E.phi, _mu, E.v_max, k * E.v_max)
    p0, pi = E.eq12(k * E.v_max, E.v_max), sp.pi
    up, down = pi / 2 + sp.atan(1 / (k * _sp)), -pi / 2 - sp.atan(1 / (k * _sp))

    def piece(label: str, b: int, var: sp.Symbol | None, dom: sp.Set, at: sp.Expr, target: sp.Set) -> Piece:
        V = sp.simplify(cmds[b][0].subs(E.phi, at) / (_mu * E.v_max))
        W = sp.simplify(cmds[b][1].subs(E.phi, at) / (_mu * k * E.v_max))
        return Piece(label, b, var, dom, at, V, W, target)

    unit, above, below = sp.Interval(-1, 1), sp.Interval.open(1, sp.oo), sp.Interval.open(-sp.oo, -1)
    near = sp.Interval.Lopen(0, 1)
    return (
        piece("branch 1 [-phi_0, phi_0]", 0, _s, unit, sp.atan(k * _s), sp.Interval(-p0, p0)),
        piece("branch 2 (phi_0, pi/2)", 1, _sp, above, sp.atan(k * _sp), sp.Interval.open(p0, pi / 2)),
        piece("branch 2 at pi/2", 1, None, sp.S.EmptySet, pi / 2, sp.FiniteSet(pi / 2)),
        piece("branch 2 (-pi/2, -phi_0)", 1, _sn, below, sp.atan(k * _sn), sp.Interval.open(-pi / 2, -p0)),
        piece("branch 2 at -pi/2", 1, None, sp.S.EmptySet, -pi / 2, sp.FiniteSet(-pi / 2)),
        piece("branch 3 [pi - phi_0, pi)", 2, _sp, near, up, sp.Interval.Ropen(pi - p0, pi)),
        piece("branch 3 at pi", 2, None, sp.S.EmptySet, pi, sp.FiniteSet(pi)),
        piece("branch 3 (-pi, -pi + phi_0]", 2, _sp, near, down, sp.Interval.Lopen(-pi, -pi + p0)),
        piece("branch 3 at -pi", 2, None, sp.S.EmptySet, -pi, sp.FiniteSet(-pi)),
        piece("branch 4 (pi/2, pi - phi_0)", 3, _sp, above, up, sp.Interval.open(pi / 2, pi - p0)),
        piece("branch 4 (-pi + phi_0, -pi/2)", 3, _sp, above, down, sp.Interval.open(-pi + p0, -pi / 2)),
    )


def _by_label(ps: Sequence[Piece]) -> dict[str, Piece]:
    return {p.label: p for p in ps}


def _evaluated(s: sp.Set) -> sp.Set:
    """A set expression with its (printed, unevaluated) unions and intersections carried out."""
    if isinstance(s, (sp.Union, sp.Intersection, sp.Complement)):
        return s.func(*[_evaluated(a) for a in s.args])
    return s


def _ordering(k: sp.Expr, dl: Deadline) -> list[Step]:
    """-pi < -pi + phi_0 < -pi/2 < -phi_0 < phi_0 < pi/2 < pi - phi_0 < pi, for this kappa_0."""
    p0, pi = sp.atan(k), sp.pi
    ends = [-pi, -pi + p0, -pi / 2, -p0, p0, pi / 2, pi - p0, pi]
    steps = [atan_reciprocal_lemma(dl)] if not k.is_number else []
    for a, b in zip(ends, ends[1:]):
        # pi/2 - atan(k) = atan(1/k) > 0 by the lemma, which sympy's sign rules then see.
        gap = sp.sympify(b - a)
        positive = gap.is_positive or gap.subs(sp.atan(k), pi / 2 - sp.atan(1 / k)).is_positive
        steps.append((f"{a} < {b}", Verdict.proved if positive else Verdict.unknown, None))
    return steps


def _representative(k: sp.Expr) -> sp.Expr:
    """kappa_0 itself when numeric; else 1 (phi_0 = pi/4), which orders the endpoints the same way
    as every kappa_0 > 0 (``_ordering``), so set identities there hold for all of them."""
    return k if k.is_number else sp.Integer(1)


def _partition_steps(k: sp.Expr, sets_fn: SetsFn, dl: Deadline, tag: str) -> list[Step]:
    """The three explicit branch sets are non-empty and disjoint, and "otherwise" is non-empty."""
    p0 = sp.atan(_representative(k))
    sets = [_evaluated(s) for s in sets_fn(p0)]
    whole = sp.Interval(-sp.pi, sp.pi)
    rest = sp.Complement(whole, sp.Union(*sets))
    dl.check()
    steps: list[Step] = []
    for i, s in enumerate([*sets, rest], start=1):
        empty = s is sp.S.EmptySet
        steps.append(
            (
                f"{tag}: branch {i} set is non-empty",
                Verdict.refuted if empty else Verdict.proved,
                {"branch": i, "phi_0_rad": float(p0)} if empty else None,
            )
        )
    for i in range(3):
        for j in range(i + 1, 3):
            common = sp.Intersection(sets[i], sets[j])
            steps.append(
                (
                    f"{tag}: branches {i + 1} and {j + 1} are disjoint",
                    Verdict.proved if common is sp.S.EmptySet else Verdict.refuted,
                    None if common is sp.S.EmptySet else {"branch_a": i + 1, "branch_b": j + 1},
                )
            )
    return steps


def _pieces_cover(k: sp.Expr, dl: Deadline) -> list[Step]:
    """Each piece covers its headings, and each branch's pieces together cover its set (as meant)."""
    ps = pieces(k)
    steps = [covers(p, k, dl) for p in ps]
    rep = _representative(k)
    sets = [_evaluated(s) for s in E.eq16_sets_union(sp.atan(rep))]
    sets.append(sp.Complement(sp.Interval(-sp.pi, sp.pi), sp.Union(*sets)))
    for b in range(4):
        targets = [p.target for p in ps if p.branch == b and p.target is not None]
        got = sp.Union(*[t.subs(k, rep) if not k.is_number else t for t in targets])
        same = sp.Complement(got, sets[b]) is sp.S.EmptySet and sp.Complement(sets[b], got) is sp.S.EmptySet
        steps.append(
            (
                f"branch {b + 1}'s pieces make up its set",
                Verdict.proved if same else Verdict.refuted,
                None if same else {"branch": b + 1},
            )
        )
    return steps


def _numbers(params: Params) -> dict[sp.Symbol, sp.Expr]:
    return {E.v_max: exact(params.v_max_mps), E.omega_max: exact(params.omega_max_radps), E.mu: sp.Integer(1)}


@functools.lru_cache(maxsize=16)
def _law_at(params: Params, sets_fn: SetsFn) -> Callable[[sp.Expr], tuple[sp.Expr, sp.Expr]]:
    """Eq. 16 at ``params`` (mu = 1) under a reading of its sets, evaluated with mpmath at DIGITS."""
    n = _numbers(params)
    v, w = E.eq16(E.phi, E.mu, E.v_max, E.omega_max, sets_fn(E.eq12(E.omega_max, E.v_max).subs(n)))
    f = sp.lambdify(E.phi, (v.subs(n), w.subs(n)), "mpmath")

    def at(phi: sp.Expr) -> tuple[sp.Expr, sp.Expr]:
        with mpmath.workdps(DIGITS):
            a, b = f(mpmath.mpf(str(sp.N(phi, DIGITS))))
        return sp.Float(a, DIGITS), sp.Float(b, DIGITS)

    return at


def _command(phi: sp.Expr, params: Params, sets_fn: SetsFn) -> tuple[sp.Expr, sp.Expr]:
    """Eq. 16's (v, omega) at one heading, mu = 1, under the given reading of its sets."""
    return _law_at(params, sets_fn)(phi)


def _printed_witness(kind: str, params: Params) -> dict[str, float]:
    """Where the printed intersections break a property, at ``params`` (mu = 1)."""
    p0 = E.eq12(exact(params.omega_max_radps), exact(params.v_max_mps))
    phi = {
        "bounds": sp.pi - sp.Rational(1, 100),
        "direction": (p0 + sp.pi / 2) / 2,
        "partition": (p0 + sp.pi / 2) / 2,
        "continuity": p0,
    }[kind]
    v, w = _command(phi, params, E.eq16_sets)
    out = {
        "phi_d_rad": float(value(phi, {})),
        "phi_0_rad": float(value(p0, {})),
        "v_mps": float(v),
        "omega_radps": float(w),
        "v_max_mps": params.v_max_mps,
        "omega_max_radps": params.omega_max_radps,
    }
    if kind == "continuity":
        below, _ = _command(phi - sp.Rational(1, 10**9), params, E.eq16_sets)
        above, _ = _command(phi + sp.Rational(1, 10**9), params, E.eq16_sets)
        out.update({"v_below_mps": float(below), "v_above_mps": float(above)})
    return out


def _reading_erratum(kind: str, params: Params, holds: str) -> Erratum:
    """The erratum of a property that holds only with Eq. 16's intersections read as unions."""
    p0 = E.phi0
    printed = tuple(typeset(s) for s in E.eq16_sets(p0)[1:])
    consequence = {
        "partition": "branches 2 and 3 are empty, so every heading outside [-phi_0, phi_0] takes the 'otherwise' "
        "(backward) branch",
        "bounds": "the 'otherwise' branch then covers phi_d -> +-pi, where v = -mu omega_max |cot(sgn(phi_d) pi - phi_d)| "
        "is unbounded",
        "direction": "forward headings in (phi_0, pi/2] take the 'otherwise' branch and drive backward",
        "continuity": "v jumps from mu v_max to -mu v_max at phi_d = phi_0",
    }[kind]
    return erratum(
        equation="16",
        printed=printed,
        finding=f"the branch sets are printed as intersections, which are empty: {consequence}; {holds}",
        witness=_printed_witness(kind, params),
        corrected=tuple(typeset(s) for s in E.eq16_sets_union(p0)[1:]),
    )


@budgeted
def check_partition(
    dl: Deadline,
    k: sp.Expr = k0,
    params: Params = PAPER,
    printed: SetsFn = E.eq16_sets,
    as_printed: bool = True,
    errata: bool = True,
) -> Outcome:
    """EQ-16-PARTITION: the branch sets cover [-pi, pi] without overlap, each non-empty; judged as
    printed (``as_printed``) or as meant, with the other reading in the details."""
    meant = _ordering(k, dl) + _partition_steps(k, E.eq16_sets_union, dl, "as meant") + _pieces_cover(k, dl)
    printed_steps = _partition_steps(k, printed, dl, "as printed")
    bad = any(v is not Verdict.proved for _, v, _ in printed_steps)
    found = _reading_erratum("partition", params, "read as unions, the four sets partition [-pi, pi]") if bad and errata else None
    if as_printed:
        steps, other = printed_steps, meant
        witness = _printed_witness("partition", params) if bad else None
    else:
        steps, other, witness = meant, printed_steps, None
    label = "as meant" if as_printed else "as printed"
    return conclude(
        steps,
        witness=witness if any(v is Verdict.refuted for _, v, _ in steps) else None,
        details={label: [{"step": n, "verdict": v.value} for n, v, _ in other]},
        erratum=found,
    )


@budgeted
def check_bounds(
    dl: Deadline, k: sp.Expr = k0, params: Params = PAPER, law: Sequence[Piece] | None = None, errata: bool = True
) -> Outcome:
    """EQ-16-BOUNDS: |v| <= mu v_max and |omega| <= mu omega_max on every piece, and mu in [0, 1];
    with ``errata``, what the printed intersections would do instead is attached."""
    ps = pieces(k) if law is None else law
    steps = [s for p in ps for s in within_unit(p, dl)]
    steps += [s for s in mu_steps(dl) if "[0, 1]" in s[0]]
    steps += saturation_steps(ps, k, dl)
    ok = all(v is Verdict.proved for _, v, _ in steps)
    return conclude(
        steps,
        witness=_piece_witness(steps, ps, params),
        erratum=_reading_erratum("bounds", params, "read as unions, the bounds hold") if ok and errata else None,
    )


def _smaller(a: sp.Expr, b: sp.Expr, var: sp.Symbol, domain: sp.Set, dl: Deadline) -> sp.Expr | None:
    """min(a, b) on the whole domain, when sympy shows one of them is never the larger."""
    if never(a > b, var, domain, dl)[0] is Verdict.proved:
        return a
    if never(b > a, var, domain, dl)[0] is Verdict.proved:
        return b
    return None


def saturation_steps(ps: Sequence[Piece], k: sp.Expr, dl: Deadline) -> list[Step]:
    """Each printed branch derived: the largest command on the curve omega = v tan(phi_d), forward
    for cos(phi_d) > 0 and backward for cos(phi_d) < 0, within |v| <= mu v_max, |omega| <= mu omega_max,
    i.e. V = sign(cos phi_d) min(1, kappa_0 / |tan phi_d|) and W = V tan(phi_d) / kappa_0; the min
    switches exactly where |tan phi_d| = kappa_0, at +-phi_0 and +-(pi - phi_0)."""
    steps: list[Step] = []
    for p in ps:
        if p.var is None:
            continue  # +-pi/2, +-pi: continuity (EQ-16-CONTINUITY) ties them to their neighbours
        dl.check()
        tan = sp.simplify(sp.tan(p.at))
        m = _smaller(sp.Integer(1), sp.simplify(k / sp.Abs(tan)), p.var, p.domain, dl)
        name = f"{p.label}: the printed branch is the saturated command along omega = v tan(phi_d)"
        if m is None:
            steps.append((name, Verdict.unknown, None))
            continue
        V = sp.sign(sp.simplify(sp.cos(p.at))) * m
        same = [identity(p.V, V, dl, points=[])[0], identity(p.W, V * tan / k, dl, points=[])[0]]
        steps.append((name, Verdict.proved if all(v is Verdict.proved for v in same) else Verdict.unknown, None))
    return steps


def _piece_witness(steps: Sequence[Step], ps: Sequence[Piece], params: Params) -> Mapping[Any, Any] | None:
    """Numbers for the first refuted piece step: the heading and command at ``params``."""
    for name, verdict, at in steps:
        if verdict is not Verdict.refuted:
            continue
        piece = next((p for p in ps if name.startswith(p.label + ":")), None)
        if piece is None or at is None:
            return at
        point = {piece.var: list(at.values())[0]} if piece.var is not None else {}
        return _numbers_at(piece, point, params)
    return None


def _numbers_at(piece: Piece, point: Mapping[Any, Any], params: Params) -> dict[str, float]:
    k = exact(params.omega_max_radps) / exact(params.v_max_mps)
    sub = {**point, k0: k}
    phi = value(piece.at.subs(sub), {})
    return {
        "phi_d_rad": float(phi),
        "v_mps": float(value(piece.V.subs(sub), {}) * exact(params.v_max_mps)),
        "omega_radps": float(value(piece.W.subs(sub), {}) * exact(params.omega_max_radps)),
    }


def _sample(piece: Piece) -> dict[sp.Symbol, sp.Expr]:
    """A representative parameter value inside the piece."""
    if piece.var is None:
        return {}
    d = piece.domain
    lo, hi = d.inf, d.sup
    guess = (
        sp.Rational(1, 2)
        if (lo == 0 and hi == 1)
        else (lo + 1 if hi is sp.oo else hi - 1 if lo is -sp.oo else (lo + hi) / 2 + sp.Rational(1, 3))
    )
    return {piece.var: guess}


def direction_steps(ps: Sequence[Piece], dl: Deadline, heading: bool = False) -> list[Step]:
    """On each piece: v cos(phi_d) >= 0 (moves toward phi_d's half-plane), and omega turns the
    direction of travel (the heading if v >= 0, the heading + pi if v < 0) toward phi_d; with
    ``heading``, omega is required to turn the heading itself toward phi_d instead."""
    steps: list[Step] = []
    for p in ps:
        dl.check()
        ahead = sp.sign(sp.simplify(p.V * sp.cos(p.at)))
        ok = ahead in (0, 1)
        behind = not ok and sp.simplify(ahead.subs(_sample(p))) == -1
        steps.append(
            (
                f"{p.label}: v cos(phi_d) >= 0",
                Verdict.proved if ok else (Verdict.refuted if behind else Verdict.unknown),
                _sample(p) if behind else None,
            )
        )
        sv = sp.sign(sp.simplify(p.V))
        travel = 0 if (heading or sv in (0, 1)) else sp.pi
        want = sp.sign(sp.simplify(sp.sin(p.at - travel)))
        got = sp.sign(sp.simplify(p.W))
        same = is_zero(sp.simplify(want - got), dl)
        at = _sample(p)
        # Not the same sign function: refuted if the signs differ at a point inside the piece.
        differ = not same and sp.simplify((want - got).subs(at)) != 0
        steps.append(
            (
                f"{p.label}: omega turns toward phi_d",
                Verdict.proved if same else (Verdict.refuted if differ else Verdict.unknown),
                None if same else at,
            )
        )
    return steps


@budgeted
def check_direction(dl: Deadline, k: sp.Expr = k0, params: Params = PAPER, law: Sequence[Piece] | None = None) -> Outcome:
    """EQ-16-DIRECTION: the command moves toward phi_d and its direction of travel turns toward it."""
    ps = pieces(k) if law is None else law
    steps = direction_steps(ps, dl)
    heading = direction_steps(ps, dl, heading=True)
    witness = None
    for name, verdict, at in steps:
        if verdict is Verdict.refuted:
            piece = next(p for p in ps if name.startswith(p.label + ":"))
            witness = _numbers_at(piece, at or {}, params)
            witness["travel_direction_rad"] = float(sp.pi) if witness["v_mps"] < 0 else 0.0
            break
    heading_ok = all(v is Verdict.proved for _, v, _ in heading)
    found = None
    if witness is not None:
        found = erratum(
            equation="16",
            printed=code("branches 3-4: omega = mu v_max tan(sgn(phi_d) pi - phi_d), mu omega_max sgn(phi_d)"),
            finding="on the backward branches omega turns the heading toward phi_d, so the direction of travel "
            "(heading + pi) turns away from it: read as the 'moving direction' of Sec. 3, the robot backs off "
            f"along a curve bending away from phi_d (a K-turn); as a heading the sign is right "
            f"({'proved' if heading_ok else 'not proved'} on every piece)",
            witness=witness,
            corrected="backward branches: omega = -mu v_max tan(sgn(phi_d) pi - phi_d) and -mu omega_max sgn(phi_d) "
            "(or drive the circle: navproof's arc law)",
        )
    return conclude(
        steps,
        witness=witness,
        erratum=found,
        details={"heading_reading": [{"step": n, "verdict": v.value} for n, v, _ in heading]},
    )


@budgeted
def check_continuity(
    dl: Deadline, k: sp.Expr = k0, params: Params = PAPER, errata: bool = True, law: Sequence[Piece] | None = None
) -> Outcome:
    """EQ-16-CONTINUITY: (v, omega) is continuous in phi_d at +-phi_0, +-pi/2, +-(pi - phi_0) and
    across +-pi (the same heading), and inside every piece."""
    P = _by_label(pieces(k) if law is None else law)
    b1, pi = P["branch 1 [-phi_0, phi_0]"], sp.pi
    steps = [continuous_inside(p, dl) for p in P.values()]
    steps += [
        meet("at phi_0", [(b1, 1, "-"), (P["branch 2 (phi_0, pi/2)"], 1, "+")], dl),
        meet(
            "at pi/2",
            [
                (P["branch 2 (phi_0, pi/2)"], sp.oo, "-"),
                (P["branch 2 at pi/2"], pi / 2, ""),
                (P["branch 4 (pi/2, pi - phi_0)"], sp.oo, "-"),
            ],
            dl,
        ),
        meet("at pi - phi_0", [(P["branch 4 (pi/2, pi - phi_0)"], 1, "+"), (P["branch 3 [pi - phi_0, pi)"], 1, "-")], dl),
        meet(
            "across pi = -pi",
            [
                (P["branch 3 [pi - phi_0, pi)"], 0, "+"),
                (P["branch 3 at pi"], pi, ""),
                (P["branch 3 at -pi"], -pi, ""),
                (P["branch 3 (-pi, -pi + phi_0]"], 0, "+"),
            ],
            dl,
        ),
        meet("at -pi + phi_0", [(P["branch 3 (-pi, -pi + phi_0]"], 1, "-"), (P["branch 4 (-pi + phi_0, -pi/2)"], 1, "+")], dl),
        meet(
            "at -pi/2",
            [
                (P["branch 4 (-pi + phi_0, -pi/2)"], sp.oo, "-"),
                (P["branch 2 at -pi/2"], -pi / 2, ""),
                (P["branch 2 (-pi/2, -phi_0)"], -sp.oo, "+"),
            ],
            dl,
        ),
        meet("at -phi_0", [(P["branch 2 (-pi/2, -phi_0)"], -1, "-"), (b1, -1, "+")], dl),
    ]
    ok = all(v is Verdict.proved for _, v, _ in steps)
    return conclude(
        steps, erratum=_reading_erratum("continuity", params, "read as unions, it is continuous") if ok and errata else None
    )


def arc_candidates() -> list[tuple[sp.Expr, sp.Expr]]:
    """Steering points to test: TurnLeft's (1 m at 60 degrees) first, then a grid of both signs."""
    grid = [sp.Rational(n, 2) for n in (-3, -1, 1, 3)]
    return [(sp.Rational(1, 2), sp.sqrt(3) / 2), *[(x, y) for x in grid for y in grid]]


def arc_mismatch(
    x: sp.Expr, y: sp.Expr, params: Params, heading: Callable[[sp.Expr, sp.Expr], sp.Expr] = E.eq14
) -> dict[str, float] | None:
    """Numbers showing Eq. 14-16's command at (x_k, y_k) is not on the circle of Eq. 13 through it,
    or None if it is: constant (v, omega) passes (x_k, y_k) iff omega (x_k^2 + y_k^2) = 2 v y_k."""
    phi = value(heading(x, y), {})
    v, w = _command(phi, params, E.eq16_sets_union)
    gap = value(w * (x**2 + y**2) - 2 * v * y, {})
    if abs(gap) < sp.Float("1e-20"):
        return None
    r = value(E.eq13(x, y), {})
    return {
        "x_k": float(value(x, {})),
        "y_k": float(value(y, {})),
        "phi_d_rad": float(value(phi, {})),
        "v_mps": float(v),
        "omega_radps": float(w),
        "r_eq13_m": float(r),
        "r_commanded_m": float(v / w) if w != 0 else math.inf,
    }


@budgeted
def check_arc(dl: Deadline, params: Params = PAPER, heading: Callable[[sp.Expr, sp.Expr], sp.Expr] = E.eq14) -> Outcome:
    """EQ-16-ARC: the (v, omega) of Eq. 16 with phi_d from Eq. 13-14 drives the circle of Eq. 13
    through (x_k, y_k)."""
    x, y = sp.Symbol("x_k", real=True), sp.Symbol("y_k", positive=True)
    # On branch 1, omega / v = tan(phi_d); the circle needs 1/r.
    ratio = sp.simplify(sp.tan(heading(x, y)) - 1 / E.eq13(x, y))
    steps: list[Step] = []
    found = []
    for px, py in arc_candidates():
        dl.check()
        miss = arc_mismatch(px, py, params, heading)
        if miss is not None:
            found.append(miss)
    steps.append(
        (
            "every tested point is on the commanded circle",
            Verdict.refuted if found else Verdict.proved,
            found[0] if found else None,
        )
    )
    p0 = float(value(E.eq12(exact(params.omega_max_radps), exact(params.v_max_mps)), {}))
    first = [f for f in found if abs(f["phi_d_rad"]) <= p0]
    one = Verdict.proved if is_zero(ratio, dl) else Verdict.refuted if first else Verdict.unknown
    steps.append(("branch 1: tan(phi_d) = 1/r", one, first[0] if one is Verdict.refuted else None))
    record = None
    if found:
        w = found[0]
        record = erratum(
            equation="16 with 13-14",
            printed="(v, omega) = (mu v_max, mu v_max tan(phi_d)), ... with phi_d of Eq. 14",
            finding=f"omega / v = tan(phi_d) is not the circle's curvature 1/r = 2 y_k/(x_k^2 + y_k^2) (it has no "
            f"length unit), and phi_d of Eq. 14 is the arrival heading, twice the bearing, which Eq. 16 treats "
            f"as a direction of travel: the point ({w['x_k']:.3g}, {w['y_k']:.3g}) gets phi_d = "
            f"{w['phi_d_rad']:.4g} rad and (v, omega) = ({w['v_mps']:.3g}, {w['omega_radps']:.3g}), a circle of "
            f"radius {round(w['r_commanded_m'], 3) if math.isfinite(w['r_commanded_m']) else w['r_commanded_m']}"
            f" m instead of {w['r_eq13_m']:.3g} m; {len(found)} of {len(arc_candidates())} test points miss",
            witness=w,
            corrected=code(
                "(v, omega) = sigma s (1, kappa), kappa = 2 y_k/(x_k^2 + y_k^2), "
                "s = mu min(v_max, omega_max/|kappa|), sigma = +1 if x_k >= 0 else -1 (navproof's arc law)"
            ),
        )
    return conclude(
        steps, erratum=record, details={"misses": found[:8], "tested": len(arc_candidates()), "branch_1_gap": sp.sstr(ratio)}
    )


STATEMENTS = {
    "EQ-16-PARTITION": "Eq. 16's branch sets{reading} cover [-pi, pi] without overlap and none is empty{where}.",
    "EQ-16-BOUNDS": "Eq. 16{meant} keeps |v| <= v_max and |omega| <= omega_max on every branch (each branch being the "
    "largest command along omega = v tan(phi_d) within them){where}.",
    "EQ-16-DIRECTION": "Eq. 16's command{meant} moves toward phi_d (v cos phi_d >= 0) and turns its direction of "
    "travel toward phi_d{where}.",
    "EQ-16-CONTINUITY": "Eq. 16's (v, omega){meant} is continuous in phi_d at +-phi_0, +-pi/2, +-(pi - phi_0) and "
    "across +-pi{where}.",
    "EQ-16-ARC": "The (v, omega) of Eq. 16, with phi_d from Eq. 13-14, drives the circle of Eq. 13 through (x_k, y_k){where}.",
}


def audits() -> list[Obligation]:
    """Eq. 16 audited for every omega_max, v_max > 0 (witnesses at the paper's values)."""
    where = " (for all omega_max, v_max > 0)"
    checks: dict[str, Callable[[float], Outcome]] = {
        "EQ-16-PARTITION": partial(check_partition, as_printed=True),
        "EQ-16-BOUNDS": check_bounds,
        "EQ-16-DIRECTION": check_direction,
        "EQ-16-CONTINUITY": check_continuity,
        "EQ-16-ARC": check_arc,
    }
    words = {"reading": " as printed", "meant": " (as meant: intersections read as unions)", "where": where}
    return [Obligation(i, "symbolic", STATEMENTS[i].format(**words), "audit", None, checks[i], stage="equations") for i in checks]


def requirements(sel: Selected) -> list[Obligation]:
    """Eq. 16 as the configuration runs it (unions), at its parameters."""
    p = sel.config.params
    k = exact(p.omega_max_radps) / exact(p.v_max_mps)
    where = f" at {sel.config.name}'s parameters"
    # The reading (unions) is part of these statements, so only refutations carry errata here.
    checks: dict[str, Callable[[float], Outcome]] = {
        "EQ-16-PARTITION": partial(check_partition, k=k, params=p, as_printed=False, errata=False),
        "EQ-16-BOUNDS": partial(check_bounds, k=k, params=p, errata=False),
        "EQ-16-DIRECTION": partial(check_direction, k=k, params=p),
        "EQ-16-CONTINUITY": partial(check_continuity, k=k, params=p, errata=False),
        "EQ-16-ARC": partial(check_arc, params=p),
    }
    words = {"reading": " (read as unions)", "meant": " (read as unions)", "where": where}
    return [
        Obligation(i, "symbolic", STATEMENTS[i].format(**words), sel.role, sel.config.name, checks[i], stage="velocity law")
        for i in checks
    ]
