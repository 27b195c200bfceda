"""The command-level judge: ``spec.commands``' premise and violation atoms over z3 doubles and
over numpy columns, and one judgement of concrete commands against a question.

Every command-level backend judges with these atoms, so "the premise holds" and "the command is
forbidden" mean the same for z3's questions, the replay of a built-in pipeline's witness
(``proofs.smt.command``), a black-box controller's calls (``proofs.blackbox``) and a user's
(v, omega) properties. The premises are stated over the raw readings and Eq. 5 as spec.pipeline
writes it (``reference_distance``), never over the pipeline under test.
"""

from __future__ import annotations

import math
import struct
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import z3

from proofs.smt.doubles import F64, fp
from proofs.smt.image import MAX_DOUBLE, monotone
from spec.commands import Forbid
from spec.derived import eq5_constants, param_values, zone_m
from spec.params import Params
from spec.regions import regions

_INF = math.inf

# ---- the reference echo distance and its thresholds on raw readings ---------------------------


def reference_distance(params: Params, i: int, d: float) -> float:
    """Eq. 5 of reading ``d`` of sensor i clipped at R_th, as spec.pipeline writes it, in doubles."""
    k, c = eq5_constants(params)
    x = (d * d + k[i]) + (2.0 * d) * c[i]
    return min(math.sqrt(x) if x >= 0.0 else math.nan, params.threshold_m)


def _bits(x: float) -> int:
    return int(struct.unpack("<q", struct.pack("<d", x))[0])


def _float(b: int) -> float:
    return float(struct.unpack("<d", struct.pack("<q", b))[0])


@lru_cache(maxsize=4096)
def threshold_reading(params: Params, i: int, distance: float) -> float:
    """The smallest reading d >= 0 whose reference echo distance is >= ``distance`` (inf if none):
    for a valid reading, echo < distance exactly when d < this (Eq. 5 is monotone for the sensor)."""
    assert monotone(params, i), i
    if reference_distance(params, i, MAX_DOUBLE) < distance:
        return _INF
    a, b = 0, _bits(MAX_DOUBLE)
    while a < b:
        m = (a + b) // 2
        if reference_distance(params, i, _float(m)) < distance:
            a = m + 1
        else:
            b = m
    return _float(a)


# ---- premises and violations: a z3 face and a numpy face each ----------------------------------


@dataclass(frozen=True)
class Point:
    """The inputs as z3 doubles (one point) or as numpy columns (a batch)."""

    d: Sequence[object]
    rho: object
    xi: object


class _Atoms:
    """The atoms of ``spec.commands`` over one kind of value (z3 terms or numpy arrays)."""

    def __init__(self, params: Params) -> None:
        self.params = params
        self.values = param_values(params)
        reg = regions(params)
        self.left, self.right, self.centre = reg.left, reg.right, reg.centre
        self.corners = reg.corner_pair
        self.n = len(params.sensors)

    def t(self, i: int, distance: float) -> float:
        return threshold_reading(self.params, i, distance)


class Z3Atoms(_Atoms):
    def valid(self, x: z3.FPRef) -> z3.BoolRef:
        return z3.And(z3.fpLEQ(fp(0.0), x), z3.fpLT(x, z3.fpPlusInfinity(F64)))

    def below(self, x: z3.FPRef, i: int, distance: float) -> z3.BoolRef:
        return z3.And(self.valid(x), z3.fpLT(x, fp(self.t(i, distance))))

    def at_least(self, x: z3.FPRef, i: int, distance: float) -> z3.BoolRef:
        return z3.And(self.valid(x), z3.fpGEQ(x, fp(self.t(i, distance))))

    def premise(self, atom: str, p: Point) -> z3.BoolRef:
        d, rho, xi = p.d, p.rho, p.xi
        op1, op2, zone, rth = self.values["op1_m"], self.values["op2_m"], zone_m(self.params), self.params.threshold_m
        c1, c6 = self.corners
        blocked_ahead = z3.Or(
            self.below(d[c1], c1, op1), self.below(d[c6], c6, op1), *(self.below(d[j], j, op2) for j in self.centre)
        )

        def side(blocked: Sequence[int], open_: Sequence[int]) -> z3.BoolRef:
            return z3.And(
                z3.Or([self.below(d[j], j, op1) for j in blocked]),
                z3.And([self.at_least(d[j], j, op1) for j in open_]),
                blocked_ahead,
            )

        match atom:
            case "invalid-reading":
                return z3.Or([z3.Not(self.valid(x)) for x in d])
            case "echo-in-zone":
                return z3.Or([self.below(x, i, zone) for i, x in enumerate(d)])
            case "free-space":
                return z3.And([self.at_least(x, i, rth) for i, x in enumerate(d)])
            case "goal-open":
                return z3.fpGT(rho, fp(self.params.goal_tol_m))
            case "zone-clear":
                return z3.And([self.at_least(x, i, zone) for i, x in enumerate(d)])
            case "left-blocked":
                return side(self.left, self.right)
            case "right-blocked":
                return side(self.right, self.left)
            case "way-ahead-free":
                ahead = [self.at_least(d[j], j, op2) for j in self.centre]
                return z3.And(self.at_least(d[c1], c1, op1), self.at_least(d[c6], c6, op1), *ahead)
            case "invalid-goal":
                return z3.Or(z3.fpIsNaN(rho), z3.fpLT(rho, fp(0.0)), z3.fpIsNaN(xi), z3.fpIsInf(xi))
        raise AssertionError(atom)

    def violation(self, name: str, v: z3.FPRef, w: z3.FPRef, xi: z3.FPRef, bound: z3.FPRef | None) -> z3.BoolRef:
        zero, vm, wm = fp(0.0), fp(self.params.v_max_mps), fp(self.params.omega_max_radps)
        match name:
            case "moves-forward":
                return z3.fpGT(v, zero)
            case "moves":
                return z3.Not(z3.And(z3.fpEQ(v, zero), z3.fpEQ(w, zero)))
            case "v-over-max":
                return z3.Not(z3.fpLEQ(z3.fpAbs(v), vm))
            case "omega-over-max":
                return z3.Not(z3.fpLEQ(z3.fpAbs(w), wm))
            case "v-not-finite":
                return z3.Or(z3.fpIsNaN(v), z3.fpIsInf(v))
            case "omega-not-finite":
                return z3.Or(z3.fpIsNaN(w), z3.fpIsInf(w))
            case "v-over-scaled":
                assert bound is not None
                return z3.Not(z3.fpLEQ(z3.fpAbs(v), bound))
            case "rotates-left":
                return z3.fpGT(w, zero)
            case "rotates-right":
                return z3.fpLT(w, zero)
            case "turns-from-goal":
                return z3.Or(z3.And(z3.fpGT(w, zero), z3.fpLT(xi, zero)), z3.And(z3.fpLT(w, zero), z3.fpGT(xi, zero)))
            case "reverses":
                return z3.fpLT(v, zero)
        raise AssertionError(name)


_Array = np.ndarray


class NumpyAtoms(_Atoms):
    def valid(self, x: _Array) -> _Array:
        return (x >= 0.0) & (x < _INF)

    def below(self, x: _Array, i: int, distance: float) -> _Array:
        return self.valid(x) & (x < self.t(i, distance))

    def at_least(self, x: _Array, i: int, distance: float) -> _Array:
        return self.valid(x) & (x >= self.t(i, distance))

    def premise(self, atom: str, d: _Array, rho: _Array, xi: _Array) -> _Array:
        op1, op2, zone, rth = self.values["op1_m"], self.values["op2_m"], zone_m(self.params), self.params.threshold_m
        c1, c6 = self.corners
        col = [d[:, i] for i in range(self.n)]
        blocked_ahead = self.below(col[c1], c1, op1) | self.below(col[c6], c6, op1)
        for j in self.centre:
            blocked_ahead = blocked_ahead | self.below(col[j], j, op2)

        def side(blocked: Sequence[int], open_: Sequence[int]) -> _Array:
            out = np.zeros(len(rho), dtype=bool)
            for j in blocked:
                out |= self.below(col[j], j, op1)
            for j in open_:
                out &= self.at_least(col[j], j, op1)
            return out & blocked_ahead

        def every(f: Callable[[int], _Array]) -> _Array:
            return np.logical_and.reduce([f(i) for i in range(self.n)])

        def some(f: Callable[[int], _Array]) -> _Array:
            return np.logical_or.reduce([f(i) for i in range(self.n)])

        with np.errstate(invalid="ignore"):
            match atom:
                case "invalid-reading":
                    return some(lambda i: ~self.valid(col[i]))
                case "echo-in-zone":
                    return some(lambda i: self.below(col[i], i, zone))
                case "free-space":
                    return every(lambda i: self.at_least(col[i], i, rth))
                case "goal-open":
                    return rho > self.params.goal_tol_m
                case "zone-clear":
                    return every(lambda i: self.at_least(col[i], i, zone))
                case "left-blocked":
                    return side(self.left, self.right)
                case "right-blocked":
                    return side(self.right, self.left)
                case "way-ahead-free":
                    out = self.at_least(col[c1], c1, op1) & self.at_least(col[c6], c6, op1)
                    for j in self.centre:
                        out &= self.at_least(col[j], j, op2)
                    return out
                case "invalid-goal":
                    return np.isnan(rho) | (rho < 0.0) | np.isnan(xi) | np.isinf(xi)
        raise AssertionError(atom)

    def bound(self, d: _Array) -> _Array:
        """v_max * min(1, D / d-bar_min) in doubles, D the nearest reference echo."""
        dist = np.array([[reference_distance(self.params, i, float(x)) for i, x in enumerate(row)] for row in d])
        nearest = dist.min(axis=1)
        dbar = self.params.dmin_bar_m
        with np.errstate(all="ignore"):
            mu = np.where(nearest >= dbar, 1.0, nearest / dbar)
            return mu * self.params.v_max_mps

    def violation(self, name: str, v: _Array, w: _Array, xi: _Array, bound: _Array | None) -> _Array:
        vm, wm = self.params.v_max_mps, self.params.omega_max_radps
        with np.errstate(invalid="ignore"):
            match name:
                case "moves-forward":
                    return v > 0.0
                case "moves":
                    return ~((v == 0.0) & (w == 0.0))
                case "v-over-max":
                    return ~(np.abs(v) <= vm)
                case "omega-over-max":
                    return ~(np.abs(w) <= wm)
                case "v-not-finite":
                    return ~np.isfinite(v)
                case "omega-not-finite":
                    return ~np.isfinite(w)
                case "v-over-scaled":
                    assert bound is not None
                    return ~(np.abs(v) <= bound)
                case "rotates-left":
                    return w > 0.0
                case "rotates-right":
                    return w < 0.0
                case "turns-from-goal":
                    return ((w > 0.0) & (xi < 0.0)) | ((w < 0.0) & (xi > 0.0))
                case "reverses":
                    return v < 0.0
        raise AssertionError(name)


@dataclass(frozen=True)
class Judged:
    """Per row of a batch: whether the question's premise held, and whether the command is the forbidden one there."""

    premise: np.ndarray
    violated: np.ndarray


def judge(
    atoms: NumpyAtoms,
    forbid: Forbid,
    d: np.ndarray,
    rho: np.ndarray,
    xi: np.ndarray,
    v: np.ndarray,
    omega: np.ndarray,
    pause: np.ndarray | None = None,
) -> Judged:
    """Judge the commands (v, omega) of the inputs (d, rho, xi) against ``forbid``.

    ``pause`` is, per row, whether the controller's state was Pause (the ``pause`` atom); a
    controller without states (a black box) passes None and cannot be asked a ``pause`` premise.
    ``violated`` is the violation under the premise: both must hold for a refutation."""
    prem = np.ones(len(rho), dtype=bool)
    for atom in forbid.premise:
        if atom == "pause":
            assert pause is not None, "a pause premise needs the controller's state"
            prem &= pause
        else:
            prem &= atoms.premise(atom, d, rho, xi)
    bound = atoms.bound(d) if forbid.violation == "v-over-scaled" else None
    bad = atoms.violation(forbid.violation, v, omega, xi, bound)
    return Judged(prem, prem & bad)


@lru_cache(maxsize=16)
def numpy_atoms(params: Params) -> NumpyAtoms:
    """The numpy atoms at ``params`` (their thresholds are bisected once per sensor and distance)."""
    return NumpyAtoms(params)


__all__ = [
    "Judged",
    "NumpyAtoms",
    "Point",
    "Z3Atoms",
    "judge",
    "numpy_atoms",
    "reference_distance",
    "threshold_reading",
]
