"""IMPL-*: the implementation equals the sympy forms of ``spec.equations``: proved, and sampled.

Where the implementation is a stage of the compiled pipeline (Eq. 5, 9, 13-16, the arc law), its
own rule-language expression is lowered to sympy and proved equal to the equation over the
stage's domain (``proofs.symbolic.stages``). Beside every proof, and alone where the code is
numpy outside the rule language (Eq. 3, 6-8, 10-12), the sympy form is lambdified and both are
evaluated on at least 1,000 points, every branch boundary among them (and the floats either side
of it): the float-level check, whose first disagreement beyond rounding refutes. ``proved`` needs
the proof to close and the sample to agree; a sample alone is ``not_refuted``, with its point
count, its domain and why no proof was made. Agreement is with the equation as navproof reads it
(``eq14_navproof``, ``eq16_sets_union``), which the implementation documents.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, replace
from functools import partial
from typing import Any

import numpy as np
import sympy as sp

from nav_impl import geometry as G
from nav_impl.compile import CompiledPipeline, Probe, Run
from nav_impl.controller import compiled_pipeline
from proofs.obligation import Obligation, Outcome
from proofs.records import Point, Sampling, Span, SymbolicDetails
from proofs.results import Verdict
from proofs.symbolic import stages
from proofs.symbolic.decide import Deadline, Step, budgeted, combine, conclude, exact
from proofs.symbolic.errata import code, erratum
from proofs.symbolic.partition import sector_sets
from spec import derived as SD
from spec import equations as E
from spec.params import Params
from spec.pipeline import STEERING
from spec.regions import regions
from spec.rules import State

MIN_POINTS = 1000

#: Why an obligation stays a sample: its implementation has no rule-language expression to lower.
_OUTSIDE = "{what} is numpy code outside the rule language, so there is no expression of it to prove"
_DERIVED = "{what} is float code of spec.derived outside the rule language, so there is no expression of it to prove"
RTOL, ATOL = 1e-9, 1e-12
Arrays = Mapping[str, np.ndarray]


def _lambdify(args: Sequence[sp.Symbol], expr: Any) -> Callable[..., Any]:
    f = sp.lambdify(args, expr, "numpy")

    def run(*xs: Any) -> Any:
        with np.errstate(all="ignore"):
            return f(*xs)

    return run


def _ulps(values: Sequence[float]) -> np.ndarray:
    """Each value and the floats one and two ulps either side: boundary points."""
    out = []
    for v in values:
        out.append(v)
        lo = hi = v
        for _ in range(2):
            lo, hi = math.nextafter(lo, -math.inf), math.nextafter(hi, math.inf)
            out += [lo, hi]
    return np.array(out, dtype=float)


@dataclass(frozen=True)
class Sample:
    """One comparison's step and the points it compared on."""

    step: Step
    sampling: Sampling


def compare(name: str, inputs: Arrays, got: Any, want: Any, angle: bool = False) -> Sample:
    """Equal within rounding at every point (angles modulo 2 pi): not refuted; else refuted at
    the first differing point."""
    got_t = got if isinstance(got, tuple) else (got,)
    want_t = want if isinstance(want, tuple) else (want,)
    n = max(np.size(v) for v in inputs.values())
    bad = np.zeros(n, dtype=bool)
    with np.errstate(all="ignore"):
        for g, w in zip(got_t, want_t):
            g = np.broadcast_to(np.asarray(g, dtype=float), (n,))
            w = np.broadcast_to(np.asarray(w, dtype=float), (n,))
            if angle:
                diff = np.abs(np.angle(np.exp(1j * (g - w))))
                bad |= ~(diff <= 1e-9)
            else:
                same = (g == w) | (np.abs(g - w) <= ATOL + RTOL * np.abs(w))
                bad |= ~same
    sampling = Sampling(n, tuple(_span(k, v) for k, v in inputs.items()))
    if n < MIN_POINTS:
        return Sample((f"{name}: at least {MIN_POINTS} points", Verdict.unknown, None), sampling)
    if not bad.any():
        return Sample((f"{name}: agrees on {n} sampled points", Verdict.not_refuted, None), sampling)
    i = int(np.argmax(bad))
    witness: dict[str, Any] = {k: float(np.broadcast_to(v, (n,))[i]) for k, v in inputs.items()}
    for j, (g, w) in enumerate(zip(got_t, want_t)):
        witness[f"impl_{j}"] = float(np.broadcast_to(np.asarray(g, dtype=float), (n,))[i])
        witness[f"spec_{j}"] = float(np.broadcast_to(np.asarray(w, dtype=float), (n,))[i])
    return Sample((f"{name}: agrees on {n} sampled points", Verdict.refuted, witness), sampling)


def _span(name: str, values: np.ndarray) -> Span:
    v = np.asarray(values, dtype=float).ravel()
    finite = v[np.isfinite(v)]
    low, high = (float(finite.min()), float(finite.max())) if finite.size else (math.nan, math.nan)
    return Span(name, low, high, int(v.size - finite.size))


def merged(samplings: Sequence[Sampling]) -> Sampling | None:
    """One sampling for several comparisons: the fewest points any of them used, each input's
    span over all of them."""
    if not samplings:
        return None
    spans: dict[str, Span] = {}
    for s in samplings:
        for sp_ in s.domain:
            old = spans.get(sp_.name)
            spans[sp_.name] = sp_ if old is None else old.union(sp_)
    return Sampling(min(s.points for s in samplings), tuple(spans.values()))


def agree(items: Sequence[Sample | Step], proofs: Sequence[Step] = (), why: str = "") -> Outcome:
    """The outcome of a symbolic proof and sampled comparisons beside it: refuted when either
    refutes, proved only when every proof step closes and no sample disagrees, not_refuted (with
    ``why``, or the proof steps left open) when only the sample holds."""
    samples = [i.step if isinstance(i, Sample) else i for i in items]
    sampling = merged([i.sampling for i in items if isinstance(i, Sample)])
    out = conclude([*proofs, *samples], sampling=sampling)
    if out.verdict is Verdict.refuted or combine(v for _, v, _ in samples) is not Verdict.not_refuted:
        return out
    points = f"no disagreement on {sampling.points} or more sampled points" if sampling else "no disagreement"
    if proofs and all(v is Verdict.proved for _, v, _ in proofs):
        return replace(out, verdict=Verdict.proved, message=f"proved symbolically ({len(proofs)} step(s)); {points}")
    reason = why or "not proved: " + "; ".join(name for name, v, _ in proofs if v is not Verdict.proved)
    return replace(out, verdict=Verdict.not_refuted, message=f"{reason}; {points}: a sample, not a proof")


def _rng(seed: int) -> np.random.Generator:
    return np.random.default_rng(seed)


def _sensor_columns(params: Params) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    s = params.sensors.sonars
    return (np.array([x.x_m for x in s]), np.array([x.y_m for x in s]), np.array([x.delta_rad for x in s]))


@functools.lru_cache(maxsize=1)
def _eq5_inverse() -> Callable[..., Any]:
    """The reading at which Eq. 5 gives a centre distance D (its larger root), solved by sympy."""
    D = sp.Symbol("D", positive=True)
    poly = sp.Poly(sp.expand(E.eq5(E.d, E.x_s, E.y_s, E.delta) ** 2 - D**2), E.d)
    root = max(sp.roots(poly), key=lambda r: r.subs({E.x_s: 0.1, E.y_s: 0.1, E.delta: 0.1, D: 1}))
    return _lambdify((E.x_s, E.y_s, E.delta, D), root)


def _readings(params: Params, rows: int, seed: int) -> np.ndarray:
    """Reading vectors: uniform, 0, range_max, and readings putting D_i on R + D_s, oP and R_th."""
    n = len(params.sensors)
    d = _rng(seed).uniform(0.0, params.range_max_m, (rows, n))
    x, y, delta = _sensor_columns(params)
    inverse = _eq5_inverse()
    rect = SD.rectangle_distances(params)
    rows_special = [np.full(n, 0.0), np.full(n, params.range_max_m)]
    for t in (SD.zone_m(params), rect.op1_m, rect.op2_m, params.threshold_m):
        s = np.nan_to_num(np.asarray(inverse(x, y, delta, t), dtype=float), nan=0.0).clip(0.0)
        rows_special += [s, np.nextafter(s, -np.inf).clip(0.0), np.nextafter(s, np.inf)]
    d[: len(rows_special)] = np.array(rows_special)
    return d


@budgeted
def check_eq3(dl: Deadline, params: Params, impl: Callable[..., tuple[np.ndarray, np.ndarray]] = G.sonar_points_body) -> Outcome:
    """IMPL-EQ-3: sonar_points_body against Eq. 3."""
    d = _readings(params, 200, 1)
    x, y, delta = _sensor_columns(params)
    spec = _lambdify((E.d, E.x_s, E.y_s, E.delta), E.eq3(E.d, E.x_s, E.y_s, E.delta))
    dl.check()
    return agree(
        why=_OUTSIDE.format(what="sonar_points_body"),
        items=[
            compare(
                "sonar_points_body",
                {"d": d.ravel(), "sensor": np.tile(np.arange(len(x)), len(d))},
                tuple(np.ravel(a) for a in impl(d, params)),
                tuple(np.ravel(np.broadcast_to(a, d.shape)) for a in spec(d, x, y, delta)),
            )
        ],
    )


def _program(params: Params, law: str, policy: str = "sector") -> CompiledPipeline:
    """The decision the controller runs at ``params`` with a law and a policy (the stages these
    checks sample, Eq. 5 to the command, do not depend on the variant)."""
    return compiled_pipeline("corrected", params, law, policy)


#: How a check obtains the compiled decision from (params, law, policy): a test passes a mutated pipeline's.
Program = Callable[..., CompiledPipeline]


def _scalar_runs(c: CompiledPipeline, d: np.ndarray, rho: np.ndarray | None = None, xi: np.ndarray | None = None) -> list[Run]:
    """The generated scalar function on every row."""
    rho = np.full(len(d), math.inf) if rho is None else rho
    xi = np.zeros(len(d)) if xi is None else xi
    return [c.run(row.tolist(), float(r), float(x)) for row, r, x in zip(d, rho, xi)]


@budgeted
def check_eq5(dl: Deadline, params: Params, program: Program = _program) -> Outcome:
    """IMPL-EQ-5: the generated D_i (scalar function and numpy evaluator) against min(Eq. 5, R_th),
    the clipped distance the decision uses (the unclipped root is no separate value there)."""
    d = _readings(params, 200, 2)
    n = len(params.sensors)
    x, y, delta = _sensor_columns(params)
    rth = sp.Symbol("R_th", positive=True)
    clip = _lambdify((E.d, E.x_s, E.y_s, E.delta, rth), sp.Min(E.eq5(E.d, E.x_s, E.y_s, E.delta), rth))
    want = np.ravel(clip(d, x, y, delta, params.threshold_m))
    pts = {"d": d.ravel(), "sensor": np.tile(np.arange(n), len(d))}
    c = program(params, "eq16")
    batched = c.batch(d).reported[:, :n]
    scalar = np.array([r.reported[:n] for r in _scalar_runs(c, d)])
    dl.check()
    return agree(
        [
            compare("generated D_i, numpy evaluator", pts, np.ravel(batched), want),
            compare("generated D_i, scalar function", pts, np.ravel(scalar), want),
        ],
        stages.eq5(c.pipeline, params, dl),
    )


def _poses(rows: int, seed: int) -> np.ndarray:
    p = np.column_stack([_rng(seed).uniform(-20, 20, (rows, 2)), _rng(seed + 1).uniform(-math.pi, math.pi, rows)])
    special = [0.0, math.pi, -math.pi, math.pi / 2, -math.pi / 2, 3 * math.pi, -1e-300]
    p[: len(special), 2] = special
    return p


@budgeted
def check_eq6(dl: Deadline, params: Params, impl: Callable[..., tuple] = G.sensor_poses_world) -> Outcome:
    """IMPL-EQ-6: sensor_poses_world against Eq. 6."""
    pose = _poses(150, 3)
    x, y, delta = _sensor_columns(params)
    m = E.eq6(E.X, E.Y, E.theta, E.x_s, E.y_s, E.delta)
    spec = _lambdify((E.X, E.Y, E.theta, E.x_s, E.y_s, E.delta), tuple(m))
    P = [pose[:, i : i + 1] for i in range(3)]
    want = tuple(np.ravel(np.broadcast_to(a, (len(pose), len(x)))) for a in spec(*P, x, y, delta))
    got = tuple(np.ravel(a) for a in impl(pose, params))
    pts = {
        "X": np.repeat(pose[:, 0], len(x)),
        "Y": np.repeat(pose[:, 1], len(x)),
        "theta": np.repeat(pose[:, 2], len(x)),
        "sensor": np.tile(np.arange(len(x)), len(pose)),
    }
    dl.check()
    return agree(
        [
            compare("sensor_poses_world (position)", pts, got[:2], want[:2]),
            compare("sensor_poses_world (angle)", pts, got[2], want[2], angle=True),
        ],
        why=_OUTSIDE.format(what="sensor_poses_world"),
    )


@budgeted
def check_eq7(
    dl: Deadline, params: Params, impl: Callable[..., tuple] = G.body_to_world, inverse: Callable[..., tuple] = G.world_to_body
) -> Outcome:
    """IMPL-EQ-7: body_to_world against Eq. 7, and world_to_body as its inverse."""
    pose = _poses(1200, 4)
    b = _rng(5).uniform(-5, 5, (len(pose), 2))
    b[:4] = [[0, 0], [1, 0], [0, 1], [-1, -1]]
    xp, yp = sp.symbols("x_p y_p", real=True)
    spec = _lambdify((E.X, E.Y, E.theta, xp, yp), E.eq7(E.X, E.Y, E.theta, xp, yp))
    want = spec(pose[:, 0], pose[:, 1], pose[:, 2], b[:, 0], b[:, 1])
    got = impl(pose, b[:, 0], b[:, 1])
    back = inverse(pose, *got)
    pts = {"X": pose[:, 0], "Y": pose[:, 1], "theta": pose[:, 2], "x_p": b[:, 0], "y_p": b[:, 1]}
    dl.check()
    return agree(
        [compare("body_to_world", pts, got, want), compare("world_to_body undoes it", pts, back, (b[:, 0], b[:, 1]))],
        why=_OUTSIDE.format(what="body_to_world and world_to_body"),
    )


@budgeted
def check_eq8(dl: Deadline, params: Params, impl: Callable[..., tuple] = G.goal_polar) -> Outcome:
    """IMPL-EQ-8: goal_polar against Eq. 8 (rho, gamma) and xi = gamma - theta, modulo 2 pi, with
    gamma and xi in (-pi, pi]."""
    pose = _poses(1200, 6)
    goal = _rng(7).uniform(-20, 20, (len(pose), 2))
    goal[:6] = pose[:6, :2] + np.array([[-1, 0], [1, 0], [0, 1], [0, -1], [-1, 1e-300], [-1, -1e-300]])
    rho, gamma = E.eq8(E.X, E.Y, E.X_F, E.Y_F)
    spec = _lambdify((E.X, E.Y, E.theta, E.X_F, E.Y_F), (rho, gamma, E.xi(gamma, E.theta)))
    want = spec(pose[:, 0], pose[:, 1], pose[:, 2], goal[:, 0], goal[:, 1])
    got = impl(pose, goal)
    pts = {"X": pose[:, 0], "Y": pose[:, 1], "theta": pose[:, 2], "X_F": goal[:, 0], "Y_F": goal[:, 1]}
    in_range = np.all([(a > -math.pi) & (a <= math.pi) for a in got[1:]])
    dl.check()
    return agree(
        [
            compare("goal_polar rho", pts, got[0], want[0]),
            compare("goal_polar gamma, xi", pts, got[1:], want[1:], angle=True),
            (
                f"gamma and xi lie in (-pi, pi] at {len(pose)} sampled points",
                Verdict.not_refuted if in_range else Verdict.refuted,
                None if in_range else {"points": float(len(pose))},
            ),
        ],
        why=_OUTSIDE.format(what="goal_polar"),
    )


@budgeted
def check_eq9(dl: Deadline, params: Params, program: Program = _program) -> Outcome:
    """IMPL-EQ-9: the generated D^L, D^C, D^R, D_min against min over the index sets derived in
    EQ-9: the numpy evaluator at chosen D_i (ties and R_th included), the scalar function at the
    D_i it computes itself from raw readings."""
    sets = sector_sets(params, exact(params.sector_tol_rad))
    n = len(params.sensors)
    Ds = sp.symbols(f"D0:{n}", real=True)
    spec = {k: _lambdify(Ds, sp.Min(*[Ds[i] for i in v])) for k, v in sets.items()}
    D = _rng(8).uniform(0.0, params.threshold_m, (1200, n))
    D[::3] = np.round(D[::3], 1)  # ties
    D[:2] = [np.full(n, params.threshold_m), np.full(n, 0.0)]
    c = program(params, "eq16")
    probed = c.probe(np.ones((len(D), n)), given={f"D{i}": D[:, i] for i in range(n)}).reported[:, n:]
    d = _readings(params, 1200, 8)
    runs = np.array([r.reported for r in _scalar_runs(c, d)])
    raw_D, scalar = runs[:, :n], runs[:, n:]
    keys = (("D^L", "L"), ("D^C", "C"), ("D^R", "R"), ("D_min", "min"))
    dl.check()
    return agree(
        [
            compare(f"generated {name}, numpy evaluator", {f"D{i}": D[:, i] for i in range(n)}, probed[:, j], spec[key](*D.T))
            for j, (name, key) in enumerate(keys)
        ]
        + [
            compare(f"generated {name}, scalar function", {f"d{i}": d[:, i] for i in range(n)}, scalar[:, j], spec[key](*raw_D.T))
            for j, (name, key) in enumerate(keys)
        ],
        stages.eq9(c.pipeline, params, dl),
    )


def _rect_params(params: Params) -> list[Params]:
    """Parameter sets varying R and D_s, including R + D_s at a sensor's y (d-bar = 0)."""
    rng = _rng(9)
    out = [
        params.replace(robot_radius_m=float(r), security_distance_m=float(s))
        for r, s in zip(rng.uniform(0.05, 1.5, MIN_POINTS), rng.uniform(0.0, 0.5, MIN_POINTS))
    ]
    ys = sorted({abs(s.y_m) for s in params.sensors.sonars if abs(s.y_m) >= 0.01})
    out += [params.replace(robot_radius_m=y, security_distance_m=0.0) for y in ys] + [params]
    return out


def _rect_spec() -> tuple[Callable[..., Any], Callable[..., Any]]:
    dbar = E.eq10(E.R, E.D_s, E.y_s, E.delta)
    return (
        _lambdify((E.R, E.D_s, E.y_s, E.delta), dbar),
        _lambdify((E.R, E.D_s, E.x_s, E.y_s, E.delta), E.eq11(dbar, E.x_s, E.y_s, E.delta)),
    )


def _rect_rows(params: Params, impl: Callable[[Params], Any]) -> tuple[dict[str, np.ndarray], np.ndarray, np.ndarray]:
    ps = _rect_params(params)
    reg = regions(params)  # the sensor pairs Eq. 10-11 use, as derived in spec
    s1, s2 = params.sensors[reg.corner_pair[0]], params.sensors[reg.edge_pair[0]]
    got = np.array([[r.dbar1_m, r.dbar2_m, r.op1_m, r.op2_m] for r in (impl(p) for p in ps)])
    dbar, op = _rect_spec()
    R = np.array([p.robot_radius_m for p in ps])
    Ds = np.array([p.security_distance_m for p in ps])
    want = np.column_stack(
        [
            dbar(R, Ds, s1.y_m, s1.delta_rad),
            dbar(R, Ds, s2.y_m, s2.delta_rad),
            op(R, Ds, s1.x_m, s1.y_m, s1.delta_rad),
            op(R, Ds, s2.x_m, s2.y_m, s2.delta_rad),
        ]
    )
    return {"R": R, "D_s": Ds}, got, want


@budgeted
def check_eq10(dl: Deadline, params: Params, impl: Callable[[Params], Any] = SD.rectangle_distances) -> Outcome:
    """IMPL-EQ-10: rectangle_distances' d-bar_1, d-bar_2 against Eq. 10 over 1,000+ (R, D_s)."""
    pts, got, want = _rect_rows(params, impl)
    dl.check()
    return agree(
        [compare("rectangle_distances d-bar", pts, (got[:, 0], got[:, 1]), (want[:, 0], want[:, 1]))],
        why=_DERIVED.format(what="rectangle_distances"),
    )


@budgeted
def check_eq11(dl: Deadline, params: Params, impl: Callable[[Params], Any] = SD.rectangle_distances) -> Outcome:
    """IMPL-EQ-11: rectangle_distances' oP-bar_1, oP-bar_2 against Eq. 11 over 1,000+ (R, D_s)."""
    pts, got, want = _rect_rows(params, impl)
    dl.check()
    return agree(
        [compare("rectangle_distances oP-bar", pts, (got[:, 2], got[:, 3]), (want[:, 2], want[:, 3]))],
        why=_DERIVED.format(what="rectangle_distances"),
    )


@budgeted
def check_eq12(dl: Deadline, params: Params, impl: Callable[[Params], float] = SD.phi0) -> Outcome:
    """IMPL-EQ-12: phi0 against Eq. 12 over 1,000+ (v_max, omega_max), range ends included."""
    rng = _rng(10)
    pairs = list(zip(rng.uniform(0.001, 10.0, MIN_POINTS), rng.uniform(0.001, 20.0, MIN_POINTS)))
    pairs += [(0.001, 0.001), (10.0, 20.0), (0.001, 20.0), (10.0, 0.001), (params.v_max_mps, params.omega_max_radps)]
    got = np.array([impl(params.replace(v_max_mps=float(v), omega_max_radps=float(w))) for v, w in pairs])
    spec = _lambdify((E.omega_max, E.v_max), E.eq12(E.omega_max, E.v_max))
    v, w = np.array(pairs).T
    dl.check()
    return agree([compare("phi0", {"v_max": v, "omega_max": w}, got, spec(w, v))], why=_DERIVED.format(what="phi0"))


def _plane(seed: int) -> tuple[np.ndarray, np.ndarray]:
    """Points of the plane, with both axes, the origin and ulp-neighbours of the x-axis."""
    rng = _rng(seed)
    x, y = rng.uniform(-3, 3, 1200), rng.uniform(-3, 3, 1200)
    ax = np.array([0.0, 1.0, -1.0, 2.5, -2.5])
    tiny = _ulps([0.0])
    x = np.concatenate([x, ax, np.zeros(5), np.full(len(tiny), -1.0), np.full(len(tiny), 1.0)])
    y = np.concatenate([y, np.zeros(5), ax, tiny, tiny])
    return x, y


def _stage(c: CompiledPipeline, given: Mapping[str, np.ndarray]) -> Probe:
    """The numpy evaluator with Forward's stage inputs fixed (all readings 1 m: valid, finite D_min)."""
    rows = len(next(iter(given.values())))
    return c.probe(np.ones((rows, len(c.tree.params.sensors))), given=given)


def _forward(x: np.ndarray, y: np.ndarray, d_obs: np.ndarray | None = None) -> dict[str, np.ndarray]:
    out = {"x_k[Forward]": x, "y_k[Forward]": y}
    return out if d_obs is None else out | {"Dmin": d_obs}


@budgeted
def check_eq13(dl: Deadline, params: Params, program: Program = _program) -> Outcome:
    """IMPL-EQ-13: the arc law's generated curvature kappa against 1/r of Eq. 13 (0 on the x-axis
    and at the origin); the radius itself is no separate value of the generated code."""
    x, y = _plane(11)
    curvature = _lambdify((E.x_k, E.y_k), E.arc_curvature(E.x_k, E.y_k))
    c = program(params, "arc")
    got = _stage(c, _forward(x, y)).values["kappa[Forward]"]
    dl.check()
    return agree(
        [compare("generated kappa, numpy evaluator", {"x_k": x, "y_k": y}, got, curvature(x, y))],
        stages.eq13(c.pipeline, params, dl),
    )


@budgeted
def check_eq14(dl: Deadline, params: Params, program: Program = _program) -> Outcome:
    """IMPL-EQ-14: the generated phi_d against Eq. 14 as navproof reads it on the x-axis."""
    x, y = _plane(12)
    spec = _lambdify((E.x_k, E.y_k), E.eq14_navproof(E.x_k, E.y_k))
    c = program(params, "eq16")
    got = _stage(c, _forward(x, y)).values["phi_d[Forward]"]
    dl.check()
    return agree(
        [compare("generated phi_d, numpy evaluator", {"x_k": x, "y_k": y}, got, spec(x, y))], stages.eq14(c.pipeline, params, dl)
    )


def _distances(params: Params, seed: int) -> np.ndarray:
    d = _rng(seed).uniform(0.0, 2 * params.dmin_bar_m, 1200)
    return np.concatenate([d, _ulps([params.dmin_bar_m, 0.0])[1:], [params.dmin_bar_m, 0.0]])


@budgeted
def check_eq15(dl: Deadline, params: Params, program: Program = _program) -> Outcome:
    """IMPL-EQ-15: the generated mu at D_min against Eq. 15, at d-bar_min and the floats around it."""
    d = _distances(params, 13)
    spec = _lambdify((E.d_obs, E.dmin_bar), E.eq15(E.d_obs, E.dmin_bar))
    c = program(params, "eq16")
    got = _stage(c, _forward(np.ones(len(d)), np.zeros(len(d)), d)).values["mu[Forward]"]
    dl.check()
    return agree(
        [compare("generated mu, numpy evaluator", {"d_obs": d}, got, spec(d, params.dmin_bar_m))],
        stages.eq15(c.pipeline, params, dl),
    )


def _headings(params: Params, seed: int) -> np.ndarray:
    p0 = SD.phi0(params)
    edges = [p0, -p0, math.pi / 2, -math.pi / 2, math.pi - p0, -(math.pi - p0), 0.0]
    ends = [math.pi, -math.pi, math.nextafter(math.pi, 0), math.nextafter(-math.pi, 0)]
    return np.concatenate([_rng(seed).uniform(-math.pi, math.pi, 1200), _ulps(edges), ends])


def _steering_point(name: str, state: State, xi: float, rho: float, params: Params) -> tuple[float, float] | None:
    """The direction policy's steering point as its data (``spec.pipeline.STEERING``) states it:
    the reference the generated points are compared with; None for a stop."""
    steer, w, reach = STEERING[name], params.sector_width_rad, params.lookahead_m
    turn = w if steer.turn_bearing_rad is None else steer.turn_bearing_rad
    angle = {State.TurnLeft: turn, State.TurnRight: -turn, State.Backward: math.pi}.get(state)
    if state is State.Forward:
        angle = min(max(xi, -w / 2), w / 2) if steer.forward_uses_goal else 0.0
        reach = min(reach, max(rho, 1e-9)) if math.isfinite(rho) else reach
    if angle is None:
        return None
    return (-reach, 0.0) if angle == math.pi else (reach * math.cos(angle), reach * math.sin(angle))


def _decisions(params: Params, seed: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Raw inputs of whole decisions: readings (on and around the thresholds), rho (none, random)
    and xi (random, and on the clamp of the centre sector)."""
    d = _readings(params, 1200, seed)
    rng = _rng(seed + 100)
    rho = np.where(rng.random(len(d)) < 0.5, rng.uniform(0.0, 3.0, len(d)), np.inf)
    half = params.sector_width_rad / 2
    xi = rng.uniform(-math.pi, math.pi, len(d))
    xi[-6:] = [half, -half, math.nextafter(half, 0.0), math.nextafter(half, 4.0), 0.0, math.pi]
    return d, rho, xi


def _composed(
    params: Params, program: Program, law: str, seed: int, spec: Callable[[np.ndarray, np.ndarray, np.ndarray], tuple]
) -> list[Sample]:
    """The generated scalar function's (v, omega) for whole decisions against ``law`` (the sympy
    form) at the reference steering point of the state it picked and its own D_min, for every
    direction policy: the policy's steering points and the law as they run together."""
    n = len(params.sensors)
    out = []
    for name in STEERING:
        prog = program(params, law, name)
        d, rho, xi = _decisions(params, seed)
        runs = _scalar_runs(prog, d, rho, xi)
        pts = [_steering_point(name, prog.tree.leaf_states[r.leaf], float(x), float(g), params) for r, x, g in zip(runs, xi, rho)]
        stop = np.array([p is None for p in pts])
        px = np.array([math.nan if p is None else p[0] for p in pts])
        py = np.array([math.nan if p is None else p[1] for p in pts])
        dmin = np.array([r.reported[n + 3] for r in runs])
        v, w = spec(px, py, dmin)
        want = (np.where(stop, 0.0, v), np.where(stop, 0.0, w))
        got = (np.array([r.v_mps for r in runs]), np.array([r.omega_radps for r in runs]))
        out.append(compare(f"generated (v, omega), scalar function, {name} policy", {"rho": rho, "xi": xi}, got, want))
    return out


@budgeted
def check_eq16(dl: Deadline, params: Params, program: Program = _program) -> Outcome:
    """IMPL-EQ-16: the generated Eq. 16 (numpy evaluator at given phi_d and mu) against Eq. 16
    (sets read as unions) at every branch boundary; the generated law at given (x_k, y_k, D_min)
    against Eq. 14 (navproof's reading) -> Eq. 15 -> Eq. 16; and whole decisions of the generated
    scalar function against the same composition at the policies' steering points."""
    phi = _headings(params, 14)
    mu = _rng(15).uniform(0.0, 1.0, len(phi))
    mu[:10] = 1.0
    sets = E.eq16_sets_union(E.eq12(E.omega_max, E.v_max))
    v, w = E.eq16(E.phi, E.mu, E.v_max, E.omega_max, sets)
    spec = _lambdify((E.phi, E.mu, E.v_max, E.omega_max), (v, w))
    heading = _lambdify((E.x_k, E.y_k), E.eq14_navproof(E.x_k, E.y_k))
    speed = _lambdify((E.d_obs, E.dmin_bar), E.eq15(E.d_obs, E.dmin_bar))
    vm, wm = params.v_max_mps, params.omega_max_radps

    def law(x: np.ndarray, y: np.ndarray, d: np.ndarray) -> tuple:
        return spec(heading(x, y), speed(d, params.dmin_bar_m), vm, wm)

    c = program(params, "eq16")
    branches = _stage(c, {"phi_d[Forward]": phi, "mu[Forward]": mu, "Dmin": np.ones(len(phi))}).commands[State.Forward]
    x, y = _plane(16)
    d = np.resize(_distances(params, 17), len(x))
    composed = _stage(c, _forward(x, y, d)).commands[State.Forward]
    dl.check()
    return agree(
        [
            compare("generated Eq. 16, numpy evaluator", {"phi_d": phi, "mu": mu}, branches, spec(phi, mu, vm, wm)),
            # The composition Eq. 14 -> 15 -> 16, evaluated stage by stage on the sympy side.
            compare("generated law, numpy evaluator", {"x_k": x, "y_k": y, "d_obs": d}, composed, law(x, y, d)),
            *_composed(params, program, "eq16", 18, law),
        ],
        stages.eq16(c.pipeline, params, dl),
    )


@budgeted
def check_arc(dl: Deadline, params: Params, program: Program = _program) -> Outcome:
    """IMPL-ARC: the generated arc law against navproof's arc law, including points with |kappa| =
    omega_max / v_max exactly, the axes and the origin; and whole decisions of the generated scalar
    function at the policies' steering points."""
    x, y = _plane(18)
    k = params.omega_max_radps / params.v_max_mps
    # Points on the circle of curvature +-k0: x = sqrt(2y/k0 - y^2) for y in (0, 2/k0).
    yy = np.linspace(0.01, 2 / k - 0.01, 50)
    xx = np.sqrt(2 * yy / k - yy**2)
    x = np.concatenate([x, xx, -xx, xx, -xx])
    y = np.concatenate([y, yy, yy, -yy, -yy])
    d = np.resize(_distances(params, 19), len(x))
    v, w = E.arc_law(E.x_k, E.y_k, E.eq15(E.d_obs, E.dmin_bar), E.v_max, E.omega_max)
    spec = _lambdify((E.x_k, E.y_k, E.d_obs, E.v_max, E.omega_max, E.dmin_bar), (v, w))

    def law(x: np.ndarray, y: np.ndarray, d: np.ndarray) -> tuple:
        return spec(x, y, d, params.v_max_mps, params.omega_max_radps, params.dmin_bar_m)

    c = program(params, "arc")
    got = _stage(c, _forward(x, y, d)).commands[State.Forward]
    dl.check()
    return agree(
        [
            compare("generated arc law, numpy evaluator", {"x_k": x, "y_k": y, "d_obs": d}, got, law(x, y, d)),
            *_composed(params, program, "arc", 20, law),
        ],
        stages.arc(c.pipeline, params, dl),
    )


CHECKS: dict[str, tuple[str, Callable[..., Outcome]]] = {
    "IMPL-EQ-3": ("nav_impl.geometry.sonar_points_body", check_eq3),
    "IMPL-EQ-5": ("the generated D_i (spec.pipeline compiled)", check_eq5),
    "IMPL-EQ-6": ("nav_impl.geometry.sensor_poses_world", check_eq6),
    "IMPL-EQ-7": ("nav_impl.geometry.body_to_world (and world_to_body)", check_eq7),
    "IMPL-EQ-8": ("nav_impl.geometry.goal_polar", check_eq8),
    "IMPL-EQ-9": ("the generated region minima", check_eq9),
    "IMPL-EQ-10": ("spec.derived.rectangle_distances (d-bar)", check_eq10),
    "IMPL-EQ-11": ("spec.derived.rectangle_distances (oP-bar)", check_eq11),
    "IMPL-EQ-12": ("spec.derived.phi0", check_eq12),
    "IMPL-EQ-13": ("the generated arc curvature", check_eq13),
    "IMPL-EQ-14": ("the generated heading phi_d", check_eq14),
    "IMPL-EQ-15": ("the generated speed factor mu", check_eq15),
    "IMPL-EQ-16": ("the generated Eq. 16 law", check_eq16),
    "IMPL-ARC": ("the generated arc law", check_arc),
}


@budgeted
def _at_all(
    dl: Deadline, check: Callable[..., Outcome], params_list: Sequence[tuple[str, Params]], equation: str, what: str
) -> Outcome:
    """One check at every selected configuration's parameters (distinct ones once)."""
    steps: list[Step] = []
    samplings: list[Sampling] = []
    for names, p in params_list:
        with np.errstate(all="ignore"):  # the inputs include overflowing boundary points on purpose
            out = check(max(dl.budget_s - dl.elapsed_s, 0.1), params=p)
        w = {c.name: c.value for c in out.witness} if isinstance(out.witness, Point) else None
        steps.append((f"at {names}'s parameters: {out.message}", out.verdict, w))
        if isinstance(out.details, SymbolicDetails) and out.details.sampling is not None:
            samplings.append(out.details.sampling)
    bad = next((w for _, v, w in steps if v is Verdict.refuted and w), None)
    found = None
    if bad is not None:
        # Not the paper's erratum but navproof's: the implementation departs from the equation.
        found = erratum(
            equation=f"{equation} (implementation)",
            printed=code(what),
            finding=f"{what} gives {bad.get('impl_0')} where the sympy form gives {bad.get('spec_0')}",
            witness={k: v for k, v in bad.items() if isinstance(v, (int, float))},
            corrected=f"make {what} agree with spec.equations at the witness",
        )
    sampling = merged(samplings)
    message = ""
    sampled = f"no disagreement on sampled points, {sampling.line()}" if sampling is not None else ""
    if all(v is Verdict.proved for _, v, _ in steps):
        message = f"proved symbolically at {len(steps)} parameter set(s); {sampled}"
    elif sampling is not None and all(v in (Verdict.proved, Verdict.not_refuted) for _, v, _ in steps):
        why = next(name for name, v, _ in steps if v is Verdict.not_refuted).split(": ", 1)[-1].split("; no disagreement")[0]
        message = f"{why}; {sampled} at {len(steps)} parameter set(s): a sample, not a proof"
    return conclude(steps, erratum=found, sampling=sampling, message=message)


def requirements(params_by_config: Mapping[str, Params]) -> list[Obligation]:
    """Implementation agreement at each distinct parameter set of the selected configurations.

    These are requirements on navproof itself, whatever configuration is selected (variant None).
    """
    groups: dict[Params, list[str]] = {}
    for name, p in params_by_config.items():
        groups.setdefault(p, []).append(name)
    params_list = [("/".join(names), p) for p, names in groups.items()]
    return [
        Obligation(
            i,
            "symbolic",
            f"{what} equals the sympy form of "
            f"{'the arc law' if i == 'IMPL-ARC' else 'Eq. ' + i.split('-')[-1]} over its domain (proved "
            f"symbolically where the implementation is a rule-language expression) and agrees with it on at "
            f"least {MIN_POINTS} sampled points including every branch boundary.",
            "requirement",
            None,
            partial(
                _at_all, check=check, params_list=params_list, equation=i.removeprefix("IMPL-").replace("EQ-", "Eq. "), what=what
            ),
            stage="implementation",
        )
        for i, (what, check) in CHECKS.items()
    ]
