"""The rule tree compiled to IEEE-754 doubles (z3 FPSort(11, 53), round to nearest even).

Every expression performs the controller's operations in its order: constants are the exact
doubles the generated code uses, +, - round to nearest even, comparisons are IEEE (false on
NaN), ``min`` is Python's builtin (keep the first argument unless a later one is smaller) for the
scalar form and NaN-propagating for the numpy form, and Invalid(i) is ``not (0.0 <= d_i < inf)``
exactly as the code generator writes it.

D_i, the clipped Eq. 5 distance, is where 8 square roots would have to be bit-blasted (too slow
to prove anything in CI), so when solving, D_i is a free double tied to its reading d_i by what is
known about the controller's function (``proofs.smt.image``): bounds per class of reading, the
exact value for NaN and +-inf readings, and, after each model, the gap or the point value that
refutes the model's choice. That keeps every answer sound: unsat is a proof for the program, and
a model counts only once its readings replay. ``exact=True`` builds D_i from the real operations
instead (used to evaluate the term on concrete inputs).
"""

from __future__ import annotations

import math
import struct
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import lru_cache

import z3

from proofs.smt.claims import Search
from proofs.smt.image import MAX_DOUBLE, distance, invert, invert_negative, monotone
from proofs.smt.replay import Witness
from proofs.smt.term import TreeTerm, expr_term
from spec.derived import eq5_constants, param_values
from spec.params import Params
from spec.pipeline import Pipeline, eq5_distance
from spec.rules import Expr, State, Tree

F64 = z3.Float64()
RNE = z3.RNE()
FLAVOURS = ("python", "numpy")  # min of the scalar form, min of the batch form


def fp(x: float) -> z3.FPRef:
    """The double ``x`` as a z3 constant, bit for bit (NaN as the canonical NaN)."""
    if math.isnan(x):
        return z3.fpNaN(F64)
    return _fp_of_bits(struct.unpack("<Q", struct.pack("<d", x))[0])


@lru_cache(maxsize=65536)
def _fp_of_bits(bits: int) -> z3.FPRef:
    # Keyed by the bit pattern: as floats, 0.0 == -0.0 would share one cache entry.
    return z3.simplify(z3.fpBVToFP(z3.BitVecVal(bits, 64), F64))


def to_float(v: z3.ExprRef) -> float:
    """A model's double as a Python float, bit for bit."""
    v = z3.simplify(v)
    if z3.is_fp_value(v) and v.isNaN():
        return math.nan
    bits = z3.simplify(z3.fpToIEEEBV(v)).as_long()
    return struct.unpack("<d", struct.pack("<Q", bits))[0]


def _same(x: z3.FPRef, value: float) -> z3.BoolRef:
    """x is exactly ``value`` (NaN for NaN)."""
    return z3.fpIsNaN(x) if math.isnan(value) else x == fp(value)


@dataclass(frozen=True)
class Reading:
    """The classes of one raw reading the controller tells apart."""

    in_range: z3.BoolRef  # 0 <= d <= range_max (-0.0 included, as 0.0 <= -0.0 in IEEE)
    beyond: z3.BoolRef  # range_max < d < inf: valid for the controller, no sonar reads it
    nan: z3.BoolRef
    pos_inf: z3.BoolRef
    neg_inf: z3.BoolRef
    negative: z3.BoolRef  # finite and < 0

    @staticmethod
    def of(d: z3.FPRef, range_max: float) -> Reading:
        """Classify ``d``."""
        zero, top, inf = fp(0.0), fp(range_max), z3.fpPlusInfinity(F64)
        return Reading(
            in_range=z3.And(z3.fpLEQ(zero, d), z3.fpLEQ(d, top)),
            beyond=z3.And(z3.fpLT(top, d), z3.fpLT(d, inf)),
            nan=z3.fpIsNaN(d),
            pos_inf=d == inf,
            neg_inf=d == z3.fpMinusInfinity(F64),
            negative=z3.And(z3.fpLT(d, zero), z3.Not(z3.fpIsInf(d))),
        )

    def domain(self, name: str) -> z3.BoolRef:
        """The readings a domain of ``spec.properties.DOMAINS`` admits."""
        if name == "sonar":
            return self.in_range
        if name == "nonfinite":
            return z3.Or(self.in_range, self.nan, self.pos_inf, self.neg_inf)
        return z3.BoolVal(True)


@dataclass(frozen=True)
class DoublePoint:
    """One evaluation point: raw readings, their clipped distances, rho, xi and side constraints."""

    d: tuple[z3.FPRef, ...]
    D: tuple[z3.FPRef, ...]
    rho: z3.FPRef
    xi: z3.FPRef  # goal bearing: any double
    constraints: tuple[z3.BoolRef, ...]


def _relation(params: Params, i: int, r: Reading, D: z3.FPRef) -> list[z3.BoolRef]:
    """What is known about D_i given the class of reading i (an over-approximation)."""
    rm = params.range_max_m
    out = [
        z3.Implies(r.nan, _same(D, distance(params, i, math.nan))),
        z3.Implies(r.pos_inf, _same(D, distance(params, i, math.inf))),
        z3.Implies(r.neg_inf, _same(D, distance(params, i, -math.inf))),
    ]
    if monotone(params, i):
        lo, mid, top = (distance(params, i, x) for x in (0.0, rm, MAX_DOUBLE))
        out += [
            z3.Implies(r.in_range, z3.And(z3.fpLEQ(fp(lo), D), z3.fpLEQ(D, fp(mid)))),
            z3.Implies(r.beyond, z3.And(z3.fpLEQ(fp(mid), D), z3.fpLEQ(D, fp(top)))),
        ]
    return out


def double_point(params: Params, domain: str, tag: str, exact: bool = False) -> DoublePoint:
    """Fresh double readings in ``domain``, and D_i (abstract or exact); rho in [0, inf], or any
    double (NaN and negative included) in the ``double`` domain."""
    n = len(params.sensors)
    d = tuple(z3.FP(f"{tag}d{i}", F64) for i in range(n))
    rho, xi = z3.FP(f"{tag}rho", F64), z3.FP(f"{tag}xi", F64)
    cons: list[z3.BoolRef] = [] if domain == "double" else [z3.Not(z3.fpIsNaN(rho)), z3.fpGEQ(rho, fp(0.0))]
    # Eq. 5 of the readings as the pipeline defines it, in the scalar form's operations.
    raw = DoubleArithmetic(DoublePoint(d, (), rho, xi, ()), param_values(params), "python")
    D = []
    for i, x in enumerate(d):
        r = Reading.of(x, params.range_max_m)
        cons.append(r.domain(domain))
        if exact:
            D.append(expr_term(eq5_distance(params, i), raw))
        else:
            Di = z3.FP(f"{tag}D{i}", F64)
            D.append(Di)
            cons += _relation(params, i, r, Di)
    return DoublePoint(d, tuple(D), rho, xi, tuple(cons))


def mirrored_point(p: DoublePoint, params: Params, domain: str, tag: str) -> DoublePoint:
    """The mirror image of ``p``: reading i is p's reading of i's mirror sensor j
    (``SensorArray.mirror_map``), rho unchanged; D'_i is p's D_j when the two sensors' Eq. 5
    constants are the same doubles."""
    k, c = eq5_constants(params)
    image = params.sensors.mirror_map()
    d = tuple(p.d[j] for j in image)
    D, cons = [], []
    for i, j in enumerate(image):
        if (k[i], c[i]) == (k[j], c[j]):
            D.append(p.D[j])
        else:
            Di = z3.FP(f"{tag}D{i}", F64)
            D.append(Di)
            cons += _relation(params, i, Reading.of(d[i], params.range_max_m), Di)
    return DoublePoint(d, tuple(D), p.rho, z3.fpNeg(p.xi), tuple(cons))


def memory_variable(i: int) -> z3.FPRef:
    """The double that memory slot i holds in every double-semantics term."""
    return z3.FP(f"m{i}", F64)


class DoubleArithmetic:
    """IEEE double semantics of the rule language at one point, for one form's ``min``."""

    def __init__(self, point: DoublePoint, values: dict[str, float], flavour: str, ordered: bool = False) -> None:
        assert flavour in FLAVOURS, flavour
        self.point = point
        self.values = values
        self.flavour = flavour
        # Terms known to be positive non-NaN doubles (bounded D_i and minima of them): their min
        # does not depend on argument order, so it is built in one canonical order, which lets
        # z3 see that min(D7, D6, D5) of the mirror image is min(D5, D6, D7).
        self._order_free = {x.get_id() for x in point.D} if ordered else set()

    def dist(self, i: int) -> z3.FPRef:
        return self.point.D[i]

    def goal(self) -> z3.FPRef:
        return self.point.rho

    def param(self, name: str) -> z3.FPRef:
        return fp(self.values[name])

    def const(self, value: float) -> z3.FPRef:
        return fp(value)

    def add(self, a: z3.FPRef, b: z3.FPRef) -> z3.FPRef:
        return z3.fpAdd(RNE, a, b)

    def sub(self, a: z3.FPRef, b: z3.FPRef) -> z3.FPRef:
        return z3.fpSub(RNE, a, b)

    def minimum(self, args: Sequence[z3.FPRef]) -> z3.FPRef:
        order_free = all(x.get_id() in self._order_free for x in args)
        if order_free:
            args = sorted(args, key=lambda x: x.get_id())
        out = args[0]
        for x in args[1:]:
            if self.flavour == "numpy":  # np.minimum(out, x): NaN from either side, else x unless out < x
                out = z3.If(z3.Or(z3.fpIsNaN(out), z3.fpIsNaN(x)), z3.fpNaN(F64), z3.If(z3.fpLT(out, x), out, x))
            else:
                out = z3.If(z3.fpLT(x, out), x, out)
        if order_free:
            self._order_free.add(out.get_id())
        return out

    def compare(self, op: str, a: z3.FPRef, b: z3.FPRef) -> z3.BoolRef:
        return {"<": z3.fpLT, "<=": z3.fpLEQ, ">": z3.fpGT, ">=": z3.fpGEQ}[op](a, b)

    def invalid(self, i: int) -> z3.BoolRef:
        d = self.point.d[i]
        return z3.Not(z3.And(z3.fpLEQ(fp(0.0), d), z3.fpLT(d, z3.fpPlusInfinity(F64))))

    def reading(self, i: int) -> z3.FPRef:
        return self.point.d[i]

    def bearing(self) -> z3.FPRef:
        return self.point.xi

    def memory(self, i: int, values: tuple[float, ...]) -> z3.FPRef:
        # Any double, not only the slot's values: a claim proved here holds whatever the
        # controller remembered (a witness replays from the initial memory).
        return memory_variable(i)

    def mul(self, a: z3.FPRef, b: z3.FPRef) -> z3.FPRef:
        return z3.fpMul(RNE, a, b)

    def div(self, a: z3.FPRef, b: z3.FPRef) -> z3.FPRef:
        return z3.fpDiv(RNE, a, b)

    def neg(self, a: z3.FPRef) -> z3.FPRef:
        return z3.fpNeg(a)

    def sqrt(self, a: z3.FPRef) -> z3.FPRef:
        return z3.fpSqrt(RNE, a)

    def abs(self, a: z3.FPRef) -> z3.FPRef:
        return z3.fpAbs(a)

    def call(self, name: str, args: Sequence[z3.FPRef]) -> z3.FPRef:
        # Uninterpreted double functions: a sound abstraction of the platform's libm (every
        # function on doubles is one model), so a witness through one counts only once it replays.
        return z3.Function(f"fp_{name}", *[F64] * (len(args) + 1))(*args)


class DoubleEncoding:
    """The double semantics at one configuration over one input domain: points and terms."""

    semantics = "double"

    def __init__(self, params: Params, domain: str = "sonar", exact: bool = False) -> None:
        self.params = params
        self.domain = domain
        self.exact = exact
        self.values = param_values(params)
        self.point = double_point(params, domain, "", exact)
        self._mirror: DoublePoint | None = None
        # NaN can reach a min only through an invalid or (for an odd array) an unbounded D_i;
        # then the scalar and numpy forms may differ, and a witness must hold for both.
        # In the sonar domain every D_i is bounded away from 0 and never NaN (monotone sensors).
        self._bounded = (
            domain == "sonar"
            and not exact
            and all(monotone(params, i) and distance(params, i, 0.0) > 0.0 for i in range(len(params.sensors)))
        )
        self.flavours = ("python",) if self._bounded else FLAVOURS

    @property
    def mirror(self) -> DoublePoint:
        """The mirrored point of ``point`` (created on first use)."""
        if self._mirror is None:
            self._mirror = mirrored_point(self.point, self.params, self.domain, "m_")
        return self._mirror

    def terms(self, tree: Tree, mirrored: bool = False) -> list[TreeTerm]:
        """The tree at the point (or its mirror), once per form whose ``min`` can differ."""
        p = self.mirror if mirrored else self.point
        return [TreeTerm(tree, DoubleArithmetic(p, self.values, f, self._bounded), mirrored) for f in self.flavours]

    def constraints(self) -> list[z3.BoolRef]:
        """Side constraints of every point made so far."""
        out = list(self.point.constraints)
        if self._mirror is not None:
            out += self._mirror.constraints
        return out

    def _representative_negatives(self) -> list[z3.BoolRef]:
        """Negative readings restricted to a few values whose D_i is known exactly: just below 0,
        at the vertex of Eq. 5's parabola, moderate, huge (D_i = R_th) and overflowing (NaN)."""
        k, c = eq5_constants(self.params)
        out = []
        for i, (x, X) in enumerate(zip(self.point.d, self.point.D)):
            reps = sorted({-5e-324, -abs(c[i]) or -1.0, -0.5, -self.params.range_max_m, -1e200, -MAX_DOUBLE})
            cls = Reading.of(x, self.params.range_max_m).negative
            out.append(z3.Implies(cls, z3.Or([z3.And(x == fp(v), _same(X, distance(self.params, i, v))) for v in reps])))
        return out

    def concretize(self, model: z3.ModelRef, search: Search) -> tuple[Witness | None, list[z3.BoolRef]]:
        """Raw readings that produce the model's D_i, and refinements for those that cannot.

        A non-negative reading is re-chosen by inverting the monotone Eq. 5 onto the model's D_i;
        when D_i falls between two consecutive images the gap is excluded. Any other reading is
        kept, and the model is told the D_i that reading really produces.
        """
        ev = lambda x: to_float(model.eval(x, model_completion=True))  # noqa: E731
        p = self.point
        ranges, refine = [], []
        for i, (x, X) in enumerate(zip(p.d, p.D)):
            dv, Dv = ev(x), ev(X)
            if not self.exact and math.isfinite(dv) and dv < 0.0:
                # A negative reading: look for one that really produces the model's D_i, else
                # search on among a few representative negative readings only.
                found = invert_negative(self.params, i, Dv)
                if found is None and not search.narrowed:
                    search.narrowed = True  # from now on unsat proves nothing (reported unknown)
                    refine += self._representative_negatives()
                ranges.append(dv if found is None else found)
                continue
            if self.exact or not (0.0 <= dv < math.inf and monotone(self.params, i)):
                ranges.append(dv)
                if not self.exact:
                    refine.append(z3.Implies(x == fp(dv), _same(X, distance(self.params, i, dv))))
                continue
            # The smallest reading with that image: inside [0, range_max] whenever D_i is an
            # image of that interval, so a sonar-domain witness stays realisable.
            got = invert(self.params, i, Dv, 0.0, MAX_DOUBLE)
            if isinstance(got, float):
                ranges.append(got)
            else:
                ranges.append(dv)
                a, b = got
                cls = z3.And(z3.fpLEQ(fp(0.0), x), z3.fpLT(x, z3.fpPlusInfinity(F64)))
                gap = z3.And(z3.fpGT(X, fp(a)), z3.fpLT(X, fp(b))) if b < math.inf else z3.fpGT(X, fp(a))
                refine.append(z3.Implies(cls, z3.Not(gap)))
        return Witness(tuple(ranges), ev(p.rho), self.params), refine


@dataclass(frozen=True)
class PipelineTerms:
    """The whole decision (``spec.pipeline``) at one symbolic point, in IEEE doubles: the state's
    code, v and omega as z3 terms over the point's readings d_i, rho and xi."""

    point: DoublePoint
    state: z3.ArithRef
    v: z3.FPRef
    omega: z3.FPRef
    memory: tuple[z3.FPRef, ...] = ()  # a stateful pipeline's memory inputs: any double each
    next_memory: tuple[z3.FPRef, ...] = ()  # what it remembers after the decision


def _remembers(pipe: Pipeline, i: int) -> Callable[[State], Expr]:
    """What memory slot i holds after a decision in each state (its command's memory)."""
    return lambda s: pipe.command(s).memory[i]


def pipeline_terms(
    pipe: Pipeline, params: Params, domain: str = "double", flavour: str = "python", exact: bool = True
) -> PipelineTerms:
    """z3 terms of ``pipe`` at fresh inputs in ``domain``, with ``flavour``'s min.

    With ``exact`` (the default) D_i is the pipeline's own Eq. 5 in FP operations, so the terms
    are the generated code's computation; otherwise D_i is the abstraction of ``double_point``.
    tan, cos, sin and atan2 are uninterpreted double functions: a sound abstraction of libm (any
    function is one model), so a model found through them counts only once it replays.
    """
    enc = DoubleEncoding(params, domain, exact=exact)
    arith = DoubleArithmetic(enc.point, enc.values, flavour)
    term = TreeTerm(pipe.tree, arith)
    return PipelineTerms(
        enc.point,
        term.state_code(),
        term.chosen(lambda s: pipe.command(s).v),
        term.chosen(lambda s: pipe.command(s).omega),
        tuple(arith.memory(i, slot.values) for i, slot in enumerate(pipe.memory)),
        tuple(term.chosen(_remembers(pipe, i)) for i in range(len(pipe.memory))),
    )
