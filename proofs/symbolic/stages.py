"""IMPL-* proofs: each stage of the compiled pipeline, lowered to sympy, proved equal to its equation.

The implementation side is the pipeline the controller is generated from (``spec.pipeline``),
folded through ``proofs.symbolic.lower``; the equation side is ``spec.equations``. Parameters
are the exact values of the configuration's doubles, phi_0 is Eq. 12 of them; a constant of the
generated code is read as the exact quantity it stands for (pi, Eq. 5's k_i and c_i) only after
a step checks that it is that quantity rounded to a double. What is proved is the formula the
code computes, over the reals; the float behaviour of its lowering is the sample's business.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import sympy as sp

from proofs.results import Verdict
from proofs.symbolic.decide import Deadline, Step, exact
from proofs.symbolic.identity import equal_on
from proofs.symbolic.lower import Lowered, SympyLowering, distance_symbol, exact_double, reading_symbol
from proofs.symbolic.partition import sector_sets
from spec import equations as E
from spec.derived import eq5_constants, param_values
from spec.params import Params
from spec.pipeline import Pipeline
from spec.rules import State

#: A constant read as an exact quantity must lie within this many units of rounding (2^-52
#: times the sum of the magnitudes of the terms that computed it) of that quantity.
ROUNDING_UNITS = 4
_EPS = sp.Rational(1, 2**52)


@dataclass(frozen=True)
class Reading:
    """A double of the generated code read as the exact quantity it was computed from."""

    name: str
    value: float
    exact: sp.Expr
    scale: sp.Expr  # the sum of the magnitudes of the terms computing it, for the rounding bound


def readings_step(readings: Sequence[Reading]) -> Step:
    """Each reading's double lies within its rounding bound of the exact quantity (40 digits)."""
    for r in readings:
        gap = sp.N(sp.Abs(exact_double(r.value) - r.exact), 40)
        if not gap <= sp.N(ROUNDING_UNITS * _EPS * r.scale, 40):
            return (f"{r.name} = {r.value!r} is not {sp.sstr(r.exact)} rounded", Verdict.refuted, {r.name: r.value})
    names = ", ".join(r.name for r in readings)
    return (f"constants read as exact quantities ({names}): each is its quantity rounded to a double", Verdict.proved, None)


def _values(params: Params) -> dict[str, sp.Expr]:
    out = {k: exact_double(v) for k, v in param_values(params).items()}
    out["phi0_rad"] = E.eq12(out["omega_max_radps"], out["v_max_mps"])
    return out


def _common(params: Params) -> list[Reading]:
    values = _values(params)
    return [
        Reading("pi", math.pi, sp.pi, sp.pi),
        Reading("pi/2", math.pi / 2, sp.pi / 2, sp.pi / 2),
        Reading("phi_0", param_values(params)["phi0_rad"], values["phi0_rad"], values["phi0_rad"]),
    ]


def lowering(
    params: Params,
    readings: Sequence[Reading] = (),
    given: Mapping[str, sp.Expr] | None = None,
    distances: Mapping[int, sp.Expr] | None = None,
) -> Lowered:
    """A sympy lowering at ``params``' exact values, reading pi, pi/2 and ``readings`` exactly."""
    constants = {r.value: r.exact for r in [*_common(params), *readings] if r.name != "phi_0"}
    return Lowered(SympyLowering(_values(params), constants, given, distances))


def _identity(name: str, impl: sp.Basic, spec: sp.Basic, domain: sp.Basic, dl: Deadline) -> Step:
    d = equal_on(impl, spec, domain, dl)
    if d.proved:
        return (f"{name}: proved equal ({d.pairs} case pair(s))", Verdict.proved, None)
    return (f"{name}: not proved symbolically, open case {d.open_case[:300]}", Verdict.unknown, None)


def eq5(pipe: Pipeline, params: Params, dl: Deadline) -> list[Step]:
    """The generated D_i of every sensor is min(Eq. 5, R_th) for every reading d_i >= 0."""
    k, c = eq5_constants(params)
    readings: list[Reading] = []
    steps: list[Step] = []
    rth = exact_double(params.threshold_m)
    for i in range(len(params.sensors)):
        x, y, delta = (exact_double(v) for v in (params.sensors[i].x_m, params.sensors[i].y_m, params.sensors[i].delta_rad))
        mine = [
            Reading(f"k_{i}", k[i], x**2 + y**2, x**2 + y**2),
            Reading(f"c_{i}", c[i], x * sp.cos(delta) + y * sp.sin(delta), sp.Abs(x * sp.cos(delta)) + sp.Abs(y * sp.sin(delta))),
        ]
        readings += mine
        impl = lowering(params, mine).expr(pipe.distances[i]).subs(reading_symbol(i), E.d)
        steps.append(_identity(f"D_{i}", impl, sp.Min(E.eq5(E.d, x, y, delta), rth), sp.true, dl))
        if steps[-1][1] is not Verdict.proved:
            break  # one open sensor leaves the obligation open; the sample decides the rest
    return [readings_step(readings), *steps]


def eq9(pipe: Pipeline, params: Params, dl: Deadline) -> list[Step]:
    """The generated D^L, D^C, D^R, D_min are the minima over Eq. 9's index sets, for all D_i."""
    n = len(params.sensors)
    sets = sector_sets(params, exact(params.sector_tol_rad))
    low = lowering(params)
    steps = []
    for j, (name, key) in enumerate((("D^L", "L"), ("D^C", "C"), ("D^R", "R"), ("D_min", "min"))):
        spec = sp.Min(*[distance_symbol(i) for i in sets[key]])
        steps.append(_identity(name, low.expr(pipe.reported[n + j]), spec, sp.true, dl))
    return steps


def _forward(pipe: Pipeline, params: Params, given: Mapping[str, sp.Expr]) -> tuple[Lowered, sp.Expr, sp.Expr]:
    low = lowering(params, given=given)
    cmd = pipe.command(State.Forward)
    return low, low.expr(cmd.v), low.expr(cmd.omega)


_POINT = {"x_k[Forward]": E.x_k, "y_k[Forward]": E.y_k, "Dmin": E.d_obs}


def eq13(pipe: Pipeline, params: Params, dl: Deadline) -> list[Step]:
    """The arc law's curvature kappa is 1/r of Eq. 13 (0 at the origin) for every (x_k, y_k)."""
    low, _, _ = _forward(pipe, params, _POINT)
    return [
        _readings_common(params),
        _identity("kappa", low.named("kappa[Forward]"), E.arc_curvature(E.x_k, E.y_k), sp.true, dl),
    ]


def eq14(pipe: Pipeline, params: Params, dl: Deadline) -> list[Step]:
    """The generated phi_d is Eq. 14 as navproof reads it on the x-axis, for every (x_k, y_k)."""
    low, _, _ = _forward(pipe, params, _POINT)
    return [_readings_common(params), _identity("phi_d", low.named("phi_d[Forward]"), E.eq14_navproof(E.x_k, E.y_k), sp.true, dl)]


def eq15(pipe: Pipeline, params: Params, dl: Deadline) -> list[Step]:
    """The generated mu is Eq. 15 at the configuration's d-bar_min, for every D_min >= 0."""
    low, _, _ = _forward(pipe, params, _POINT)
    spec = E.eq15(E.d_obs, _values(params)["dmin_bar_m"])
    return [_identity("mu", low.named("mu[Forward]"), spec, sp.true, dl)]


#: Where Eq. 16's generated v departs from the equation on purpose: |cot| near +-pi/2 is ~6e-17
#: in doubles, and the code commands exactly 0 there (a float-level choice no real proof can close).
BAND = exact_double(1e-15)
_BAND = (
    "v on | |phi_d| - pi/2 | <= 1e-15 is not Eq. 16: the code commands 0 there (|cot| is ~6e-17 in doubles) "
    "where the equation gives mu omega_max |cot phi_d| (at most about 1e-15 omega_max), a float-level "
    "choice no real proof closes"
)


def eq16(pipe: Pipeline, params: Params, dl: Deadline) -> list[Step]:
    """The generated Eq. 16 at phi_d in [-pi, pi], mu in [0, 1]: omega everywhere, v off the band
    | |phi_d| - pi/2 | <= 1e-15 and, where it holds, on the band too; and the generated law at a
    point is the generated Eq. 16 at the generated phi_d and mu (one expression)."""
    vals = _values(params)
    vm, wm = vals["v_max_mps"], vals["omega_max_radps"]
    stage = {"phi_d[Forward]": E.phi, "mu[Forward]": E.mu, "Dmin": E.d_obs}
    _, v, w = _forward(pipe, params, stage)
    sv, sw = E.eq16(E.phi, E.mu, vm, wm, E.eq16_sets_union(E.eq12(wm, vm)))
    domain = sp.And(E.phi >= -sp.pi, E.phi <= sp.pi, E.mu <= 1)
    off_band = sp.And(domain, sp.Abs(sp.Abs(E.phi) - sp.pi / 2) > BAND)
    # With phi_d, mu and D_min given, nothing else is left in (v, omega): the law reaches
    # (x_k, y_k) only through the phi_d node and D_min only through mu and its finiteness test.
    composed = (v.free_symbols | w.free_symbols) <= {E.phi, E.mu, E.d_obs}
    off, whole = _identity("v off the band", v, sv, off_band, dl), _identity("v", v, sv, domain, dl)
    if off[1] is Verdict.proved and whole[1] is not Verdict.proved:
        whole = (_BAND, whole[1], whole[2])
    return [
        _readings_common(params),
        _identity("omega", w, sw, domain, dl),
        off,
        whole,
        (
            "the law at (x_k, y_k, D_min) is Eq. 16 at the generated phi_d (Eq. 14) and mu (Eq. 15)",
            Verdict.proved if composed else Verdict.unknown,
            None,
        ),
    ]


def arc(pipe: Pipeline, params: Params, dl: Deadline) -> list[Step]:
    """The generated arc law is navproof's arc law at mu of Eq. 15, for every (x_k, y_k, D_min)."""
    vals = _values(params)
    _, v, w = _forward(pipe, params, _POINT)
    sv, sw = E.arc_law(E.x_k, E.y_k, E.eq15(E.d_obs, vals["dmin_bar_m"]), vals["v_max_mps"], vals["omega_max_radps"])
    return [_readings_common(params), _identity("v", v, sv, sp.true, dl), _identity("omega", w, sw, sp.true, dl)]


def _readings_common(params: Params) -> Step:
    return readings_step(_common(params))
