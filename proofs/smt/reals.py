"""The rule tree compiled to z3 reals: exact arithmetic over the image of the raw readings.

Every parameter and every Eq. 5 constant k_i, c_i is the exact rational of the float the
controller uses (0.1 means 3602879701896397/2^55, not 1/10). A raw reading d_i in [0, range_max]
enters through its distance U_i = sqrt(d_i^2 + k_i + 2 d_i c_i): Eq. 5 is a continuous parabola
under the root, so the readings' image is one interval per sensor and U_i ranges over it, then
D_i = min(U_i, R_th). Each model's U_i maps back to the unique reading in [0, range_max] that
gives it, so every witness is a sonar vector a robot could read. Quantifying over U_i rather than
over d_i with U_i^2 = d_i^2 + ... keeps the problem linear: the nonlinear form took 50 s where
this takes 10 ms. The image endpoints are square roots; they are enclosed by rationals 2^-128
wide (so an unsat answer is still a proof) and tightened if a model ever lands in the sliver.

Invalid(i) is false: a reading in [0, range_max] is never NaN, infinite or negative (invalid
readings are the double semantics' business). SUP-PARAMETRIC leaves R, D_s, D-bar and R_th free
and derives oP1, oP2 inside the encoding from Eq. 10-11 (the only nonlinear constraints).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from fractions import Fraction

import z3

from proofs.smt.budget import Budget
from proofs.smt.claims import Search
from proofs.smt.replay import Witness
from proofs.smt.term import TreeTerm
from spec.derived import eq5_constants, eq5_readings, param_values
from spec.errors import ParameterError
from spec.params import Params
from spec.regions import regions
from spec.rules import Tree

#: Budget of the lemma that oP1 <= oP2 over a range of zones (seconds).
ORDER_LEMMA_S = 10.0

_OPS = {"<": lambda a, b: a < b, "<=": lambda a, b: a <= b, ">": lambda a, b: a > b, ">=": lambda a, b: a >= b}


def rational(x: float) -> z3.RatNumRef:
    """The exact rational value of a double."""
    f = Fraction(x)
    return z3.RatVal(f.numerator, f.denominator)


def _fraction(v: z3.ExprRef) -> Fraction:
    """A model value (rational, or algebraic when the parameters' Eq. 11 is involved) as a rational."""
    if z3.is_algebraic_value(v):
        v = v.approx(60)
    assert z3.is_rational_value(v), v
    return Fraction(v.numerator_as_long(), v.denominator_as_long())


@dataclass
class RealParams:
    """What each Param node and the clip threshold mean in one real encoding."""

    values: dict[str, z3.ArithRef]
    threshold: z3.ArithRef
    constraints: list[z3.BoolRef] = field(default_factory=list)
    free: dict[str, z3.ArithRef] = field(default_factory=dict)  # Params field -> variable
    memory: dict[int, z3.ArithRef] = field(default_factory=dict)  # slot -> variable, shared by every point


def fixed_params(params: Params) -> RealParams:
    """Every parameter at the exact value of its float (oP1, oP2 as the controller computed them)."""
    return RealParams({k: rational(v) for k, v in param_values(params).items()}, rational(params.threshold_m))


def _eq11_square(params: Params, i: int, zone: z3.ArithRef) -> z3.ArithRef:
    """oP-bar^2 for sensor i as a polynomial in zone = R + D_s (Eq. 10 into Eq. 11)."""
    s = params.sensors[i]
    side = math.copysign(1.0, s.delta_rad)
    dbar = (zone - rational(side * s.y_m)) / rational(side * math.sin(s.delta_rad))
    return dbar * dbar + rational(eq5_constants(params)[0][i]) + 2 * dbar * rational(eq5_constants(params)[1][i])


def _order_lemma(params: Params, lo: float, hi: float) -> bool:
    """Whether oP1 <= oP2 for every zone in [lo, hi]: one univariate polynomial inequality."""
    reg = regions(params)
    z = z3.Real("zone")
    s = z3.Solver()
    s.add(
        z >= rational(lo),
        z <= rational(hi),
        _eq11_square(params, reg.corner_pair[0], z) > _eq11_square(params, reg.edge_pair[0], z),
    )
    return Budget(ORDER_LEMMA_S).check(s) == z3.unsat


def free_params(params: Params, box: Mapping[str, tuple[float, float]], exact: bool = False) -> RealParams:
    """R, D_s, D-bar, R_th free in ``box`` (D-bar < R_th), oP1 and oP2 derived by Eq. 10-11.

    Eq. 10: d-bar = (R + D_s - y) / sin(delta) on the left corner and edge sensors; Eq. 11:
    oP-bar >= 0 with oP-bar^2 = d-bar^2 + k + 2 d-bar c (the sensor's Eq. 5 constants). With
    ``exact`` that square is a constraint (nonlinear, slow); otherwise oP1 and oP2 keep only what
    z3 proves of them first over the whole box, oP1 <= oP2: a sound relaxation that is linear.
    """
    env = fixed_params(params)
    free = {name: z3.Real(f"param_{name}") for name in box}
    for name, (lo, hi) in box.items():
        env.constraints += [free[name] >= rational(lo), free[name] <= rational(hi)]
        env.values[name] = free[name]
    env.constraints.append(free["dbar_m"] < free["threshold_m"])
    env.threshold = free["threshold_m"]
    zone = free["robot_radius_m"] + free["security_distance_m"]
    reg = regions(params)
    ops = {}
    for name, i in (("op1_m", reg.corner_pair[0]), ("op2_m", reg.edge_pair[0])):
        ops[name] = env.values[name] = z3.Real(f"param_{name}")
        env.constraints.append(ops[name] >= 0)
        if exact:
            env.constraints.append(ops[name] * ops[name] == _eq11_square(params, i, zone))
    zlo = box["robot_radius_m"][0] + box["security_distance_m"][0]
    zhi = box["robot_radius_m"][1] + box["security_distance_m"][1]
    if not exact and _order_lemma(params, zlo, zhi):
        env.constraints.append(ops["op1_m"] <= ops["op2_m"])
    env.free = free
    return env


@dataclass(frozen=True)
class RealPoint:
    """One evaluation point: Eq. 5 distances U_i (unclipped) and D_i (clipped), rho, side constraints."""

    U: tuple[z3.ArithRef, ...]
    D: tuple[z3.ArithRef, ...]
    rho: z3.ArithRef
    constraints: tuple[z3.BoolRef, ...]
    tag: str = ""


def _radicand(params: Params, i: int, d: Fraction) -> Fraction:
    k, c = eq5_constants(params)
    return d * d + Fraction(k[i]) + 2 * d * Fraction(c[i])


def _extreme_readings(params: Params, i: int) -> tuple[Fraction, Fraction]:
    """The readings in [0, range_max] where Eq. 5 is smallest and largest (a parabola in d)."""
    _, c = eq5_constants(params)
    rm = Fraction(params.range_max_m)
    low = min(max(-Fraction(c[i]), Fraction(0)), rm)
    high = max((Fraction(0), rm), key=lambda d: _radicand(params, i, d))
    return low, high


def _sqrt_bound(q: Fraction, bits: int, upper: bool) -> Fraction:
    """A rational within 2^-bits of sqrt(q), below it (or above it when ``upper``)."""
    scaled = q * 4**bits
    root = math.isqrt(scaled.numerator // scaled.denominator)
    return Fraction(root + 1 if upper else root, 2**bits)


def image_bounds(params: Params, i: int, bits: int) -> tuple[Fraction, Fraction]:
    """Rationals enclosing Eq. 5's exact image of [0, range_max] for sensor i, 2^-bits wide."""
    low, high = _extreme_readings(params, i)
    return (_sqrt_bound(_radicand(params, i, low), bits, False), _sqrt_bound(_radicand(params, i, high), bits, True))


def reading_for(params: Params, i: int, u: Fraction) -> float:
    """The raw reading whose exact Eq. 5 distance is ``u`` (nearest double), clamped to the image."""
    k, c = eq5_constants(params)
    low, high = _extreme_readings(params, i)
    r = u * u
    if u < 0 or r <= _radicand(params, i, low):
        return float(low)
    if r >= _radicand(params, i, high):
        return float(high)
    roots = eq5_readings(k[i], c[i], u)
    inside = [x for x in reversed(roots or ()) if 0.0 <= x <= params.range_max_m]
    return inside[0] if inside else float(low)


#: Width 2^-BOUND_BITS of the rational enclosure of each image endpoint: far below a double's
#: resolution, so a model only lands between enclosure and image when a claim is that tight.
BOUND_BITS = 128
MAX_BOUND_BITS = 2048  # a model that needs a distance exactly at an image endpoint stops the chase here


def _distance(U: z3.ArithRef, threshold: z3.ArithRef) -> z3.ArithRef:
    # Python's min(u, R_th) keeps u unless R_th < u; in reals that is the paper's clip.
    return z3.If(threshold < U, threshold, U)


def real_point(params: Params, env: RealParams, tag: str) -> RealPoint:
    """Fresh Eq. 5 distances ranging over (a rational enclosure of) the image of [0, range_max]."""
    n = len(params.sensors)
    U = tuple(z3.Real(f"{tag}U{i}") for i in range(n))
    rho = z3.Real(f"{tag}rho")
    cons: list[z3.BoolRef] = [rho >= 0]
    for i, u in enumerate(U):
        lo, hi = image_bounds(params, i, BOUND_BITS)
        cons += [u >= z3.RealVal(lo), u <= z3.RealVal(hi)]
    return RealPoint(U, tuple(_distance(u, env.threshold) for u in U), rho, tuple(cons), tag)


def mirrored_point(p: RealPoint, params: Params, env: RealParams, tag: str) -> RealPoint:
    """The mirror image of ``p``: reading i is p's reading of i's mirror sensor j
    (``SensorArray.mirror_map``), rho unchanged.

    When sensors i and j have the same Eq. 5 constants (a symmetric array, as Table 1) the
    mirrored U'_i is p's U_j. Otherwise the shared raw reading d is made explicit, with
    U^2 = d^2 + k + 2 d c for both sensors (nonlinear, slower, exact).
    """
    k, c = eq5_constants(params)
    image = params.sensors.mirror_map()
    U, cons = [], []
    for i, j in enumerate(image):
        if (k[i], c[i]) == (k[j], c[j]):
            U.append(p.U[j])
            continue
        d, u = z3.Real(f"{tag}d{j}"), z3.Real(f"{tag}U{i}")
        cons += [
            d >= 0,
            d <= rational(params.range_max_m),
            u >= 0,
            p.U[j] >= 0,
            u * u == d * d + rational(k[i]) + 2 * d * rational(c[i]),
            p.U[j] * p.U[j] == d * d + rational(k[j]) + 2 * d * rational(c[j]),
        ]
        U.append(u)
    return RealPoint(tuple(U), tuple(_distance(u, env.threshold) for u in U), p.rho, tuple(cons), tag)


class RealArithmetic:
    """Exact real semantics of the rule language at one point."""

    def __init__(self, point: RealPoint, env: RealParams, params: Params) -> None:
        self.point = point
        self.env = env
        self.params = params
        self._readings: dict[int, z3.ArithRef] = {}

    def dist(self, i: int) -> z3.ArithRef:
        return self.point.D[i]

    def goal(self) -> z3.ArithRef:
        return self.point.rho

    def param(self, name: str) -> z3.ArithRef:
        return self.env.values[name]

    def const(self, value: float) -> z3.ArithRef:
        return rational(value)

    def add(self, a: z3.ArithRef, b: z3.ArithRef) -> z3.ArithRef:
        return a + b

    def sub(self, a: z3.ArithRef, b: z3.ArithRef) -> z3.ArithRef:
        return a - b

    def minimum(self, args: Sequence[z3.ArithRef]) -> z3.ArithRef:
        out = args[0]
        for x in args[1:]:
            out = z3.If(x < out, x, out)
        return out

    def compare(self, op: str, a: z3.ArithRef, b: z3.ArithRef) -> z3.BoolRef:
        return _OPS[op](a, b)

    def invalid(self, i: int) -> z3.BoolRef:
        # Readings are constrained to [0, range_max]: never NaN, infinite or negative.
        return z3.BoolVal(False)

    def reading(self, i: int) -> z3.ArithRef:
        # The raw reading itself is only needed by rules that name d_i outside Eq. 5; tying it to
        # U_i is nonlinear, so the constraint is added only when such a rule is encoded.
        if i not in self._readings:
            k, c = eq5_constants(self.params)
            d, u = z3.Real(f"{self.point.tag}d{i}"), self.point.U[i]
            self.env.constraints += [d >= 0, d <= rational(self.params.range_max_m)]
            self.env.constraints.append(u * u == d * d + rational(k[i]) + 2 * d * rational(c[i]))
            self._readings[i] = d
        return self._readings[i]

    def bearing(self) -> z3.ArithRef:
        return z3.Real(f"{self.point.tag}xi")

    def memory(self, i: int, values: tuple[float, ...]) -> z3.ArithRef:
        # Every value the slot may hold: a claim proved here holds whatever the controller
        # remembered, and a witness says which memory it needs (Witness.memory). One variable
        # per slot for every point: a second point (the mirror image) is the same controller at
        # the same tick, and sees that memory through the slot's mirror (TreeTerm).
        if i not in self.env.memory:
            m = z3.Real(f"m{i}")
            if values:
                self.env.constraints.append(z3.Or([m == rational(v) for v in values]))
            self.env.memory[i] = m
        return self.env.memory[i]

    def mul(self, a: z3.ArithRef, b: z3.ArithRef) -> z3.ArithRef:
        return a * b

    def div(self, a: z3.ArithRef, b: z3.ArithRef) -> z3.ArithRef:
        # z3's real division by zero is some unspecified value: a sound abstraction of IEEE's
        # +-inf or NaN, so a model found through it counts only once it replays.
        return a / b

    def neg(self, a: z3.ArithRef) -> z3.ArithRef:
        return -a

    def sqrt(self, a: z3.ArithRef) -> z3.ArithRef:
        return z3.Sqrt(a)

    def abs(self, a: z3.ArithRef) -> z3.ArithRef:
        return z3.If(a >= 0, a, -a)

    def call(self, name: str, args: Sequence[z3.ArithRef]) -> z3.ArithRef:
        # Uninterpreted: sound (every real function is one model of it), so witnesses must replay.
        return z3.Function(f"real_{name}", *[z3.RealSort()] * (len(args) + 1))(*args)


class RealEncoding:
    """The real semantics at one configuration (or over the parameter box): points and terms."""

    semantics = "real"

    def __init__(self, params: Params, env: RealParams | None = None) -> None:
        self.params = params
        self.env = env or fixed_params(params)
        self.point = real_point(params, self.env, "")
        self._mirror: RealPoint | None = None

    @property
    def mirror(self) -> RealPoint:
        """The mirrored point of ``point`` (created on first use)."""
        if self._mirror is None:
            self._mirror = mirrored_point(self.point, self.params, self.env, "m_")
        return self._mirror

    def terms(self, tree: Tree, mirrored: bool = False) -> list[TreeTerm]:
        """The tree at the point (or its mirror); one term (reals have no NaN, so scalar and numpy coincide)."""
        return [TreeTerm(tree, RealArithmetic(self.mirror if mirrored else self.point, self.env, self.params), mirrored)]

    def constraints(self) -> list[z3.BoolRef]:
        """Side constraints of every point made so far and of the parameters."""
        out = [*self.env.constraints, *self.point.constraints]
        if self._mirror is not None:
            out += self._mirror.constraints
        return out

    def concretize(self, model: z3.ModelRef, search: Search) -> tuple[Witness | None, list[z3.BoolRef]]:
        """The model's distances as raw readings (nearest doubles), rho and free parameters.

        A distance that fell between an image endpoint and its rational enclosure becomes the
        endpoint's reading, and the enclosure of that endpoint is tightened for the next model.
        """
        ev = lambda x: _fraction(model.eval(x, model_completion=True))  # noqa: E731
        params = self.params
        if self.env.free:
            try:
                params = params.replace(**{k: float(ev(v)) for k, v in self.env.free.items()})
            except ParameterError:
                return None, []
        ranges, refine = [], []
        for i, u in enumerate(self.point.U):
            value = ev(u)
            exact_lo, exact_hi = (_radicand(self.params, i, x) for x in _extreme_readings(self.params, i))
            outside = value < 0 or value * value < exact_lo or value * value > exact_hi
            bits = search.bits.get(i, BOUND_BITS)
            if outside and bits < MAX_BOUND_BITS:
                # A sound tightening (the enclosure still contains the image): unsat still proves.
                search.bits[i] = bits * 4
                lo, hi = image_bounds(self.params, i, bits * 4)
                refine += [u >= z3.RealVal(lo), u <= z3.RealVal(hi)]
            ranges.append(reading_for(self.params, i, value))
        memory = tuple(float(ev(m)) for _, m in sorted(self.env.memory.items()))
        return Witness(tuple(ranges), float(ev(self.point.rho)), params, tuple(self.env.free), memory), refine
