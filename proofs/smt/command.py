"""Decide one command-level property (``spec.commands``) for one configuration: an Outcome.

The question "is there an input where the premise holds and the command (v, omega) of the whole
pipeline is the forbidden one?" is asked in IEEE doubles, per form (the scalar form's ``min``,
then numpy's where the domain lets a D_i be NaN) and per state the tree can pick:

1. a deterministic sample of the domain (thresholds, special values, free space) is run through
   the compiled pipeline; a violation there is a concrete witness at once;
2. z3 is asked whether the premise lets the tree pick the state at all (comparisons only: fast);
   a model of that is replayed too;
3. only then the state's command goes in. Products, quotients and libm calls of non-constant
   operands are fresh doubles tied to their operands by facts true of IEEE-754 (NaN, zero and
   sign rules; rounding is monotone; x*1 = x) and of any libm within an ulp (sin, cos in [-1, 1]
   with their signs, atan2 within [-pi, pi]); bit-blasting a 53-bit multiplier would not finish.
   A model is concretised into raw readings, rho and xi and replayed; one that does not show the
   violation is refined (the true D_i of its readings, the true value of each operation at its
   operands) and asked again.

``proved`` only ever comes from unsat in every (form, state); ``refuted`` only from a witness
that replays on the compiled pipeline (the scalar ``run`` and the numpy ``batch``); a timeout is
``unknown``. The premises are stated over the raw readings and Eq. 5 as spec.pipeline writes it
(``reference_distance``), never over the pipeline under test.
"""

from __future__ import annotations

import math
import struct
from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np
import z3

from nav_impl.compile import BatchRun, CompiledPipeline, compile_pipeline
from proofs.obligation import Outcome
from proofs.records import Behaviour, CommandReplay, Inputs, SmtDetails, SmtWitness
from proofs.results import Verdict
from proofs.smt.budget import Budget
from proofs.smt.claims import Search
from proofs.smt.doubles import F64, DoubleArithmetic, DoubleEncoding, DoublePoint, fp, to_float
from proofs.smt.ieee import libm_facts, product_facts, quotient_facts, sum_facts
from proofs.smt.image import monotone
from proofs.smt.judge import Judged, NumpyAtoms, Point, Z3Atoms, judge, threshold_reading
from proofs.smt.term import TreeTerm, expr_term
from spec.commands import CATALOGUE, CommandProperty, Forbid, command_properties_for
from spec.configs import Config
from spec.derived import param_values, zone_m
from spec.params import Params
from spec.pipeline import Pipeline, eq5_distance
from spec.regions import regions
from spec.rules import Const, Div, Expr, Mul, Param, Select, State, ge
from spec.supervisor import VARIANTS, quantities

#: Longest single z3 check (seconds) for Table 1's 8 sonars: a property's budget is shared by many
#: small checks. A larger array gets more in proportion to the square of its size (the facts
#: between the products that bound the speed are pairwise): ring360's 16 sonars need ~20 s.
CHECK_S = 5.0
_CHECK_SONARS = 8
#: Most time one property takes at one configuration (seconds), whatever the obligation's budget:
#: ``prove --variant all`` runs 30 of them.
PROPERTY_S = 45.0
#: Refinement rounds per (form, state) before the answer is ``unknown``.
ROUNDS = 25
#: Rows of the deterministic sample per question.
SAMPLE_ROWS = 8192

_INF = math.inf
_Array = np.ndarray


# ---- the replay ---------------------------------------------------------------------------------


@dataclass(frozen=True)
class _Program:
    """One configuration's pipeline compiled, with what its questions need to judge a run."""

    pipe: Pipeline
    params: Params
    compiled: CompiledPipeline
    face: NumpyAtoms

    def judge(self, forbid: Forbid, d: _Array, rho: _Array, xi: _Array) -> tuple[Judged, BatchRun]:
        """Per row: the numpy form's run and its judgement."""
        with np.errstate(all="ignore"):
            run = self.compiled.batch(d, rho, xi)
        pause = self.compiled.tree.leaf_codes[run.leaf] == State.Pause.code
        return judge(self.face, forbid, d, rho, xi, run.v_mps, run.omega_radps, pause), run

    def replay(self, forbid: Forbid, ranges: Sequence[float], rho: float, xi: float) -> CommandReplay | None:
        """Both forms on one input; the record if the premise holds and some form commits the violation."""
        d, r, x = np.array([list(ranges)], dtype=float), np.array([rho]), np.array([xi])
        numpy_form, run = self.judge(forbid, d, r, x)
        s = self.compiled.run(list(ranges), rho, xi)
        tree = self.compiled.tree
        scalar_state = tree.leaf_states[s.leaf]
        pause = np.array([scalar_state is State.Pause])
        scalar_form = judge(self.face, forbid, d, r, x, np.array([s.v_mps]), np.array([s.omega_radps]), pause)
        forms = tuple(f for f, j in (("scalar", scalar_form), ("numpy", numpy_form)) if j.violated[0])
        if not forms:
            return None
        leaf = int(run.leaf[0])
        return CommandReplay(
            xi_rad=float(xi),
            scalar_state=scalar_state.value,
            scalar_leaf=tree.leaf_paths[s.leaf],
            scalar_v_mps=float(s.v_mps),
            scalar_omega_radps=float(s.omega_radps),
            numpy_state=tree.leaf_states[leaf].value,
            numpy_v_mps=float(run.v_mps[0]),
            numpy_omega_radps=float(run.omega_radps[0]),
            violated_by=forms,
        )


# ---- the deterministic sample --------------------------------------------------------------------


def _sample(program: _Program, domain: str, seed: int) -> tuple[_Array, _Array, _Array]:
    """Readings, rho and xi for SAMPLE_ROWS rows: free space, readings on and near every reference
    threshold, uniform readings, and (as the domain allows) NaN, +-inf, negatives and huge values."""
    params = program.params
    rng = np.random.default_rng(seed)
    n, rm = len(params.sensors), params.range_max_m
    v = param_values(params)
    dists = (zone_m(params), v["op1_m"], v["op2_m"], params.threshold_m, v["op1_m"] + v["dbar_m"], v["op2_m"] + v["dbar_m"])
    offsets = (-0.03, -0.01, -1e-12, 0.0, 0.01, 0.03)
    near = [
        [t + off for dist in dists if math.isfinite(t := threshold_reading(params, i, dist)) for off in offsets] for i in range(n)
    ]
    special = [math.nan, math.inf, -math.inf, -0.5, -1e-300] if domain != "sonar" else []
    if domain == "double":
        special += [1e300, 7.0]
    rows = SAMPLE_ROWS
    d = np.where(rng.random((rows, n)) < 0.5, rm, rng.uniform(0.0, rm, (rows, n)))
    for row in range(rows):
        for i in rng.choice(n, size=int(rng.integers(1, 4)), replace=False):
            pool = near[i] + special if special and rng.random() < 0.3 else near[i]
            if pool:
                d[row, i] = pool[int(rng.integers(len(pool)))]
    d[: rows // 8] = rm  # free space
    if domain == "sonar":
        d = np.clip(d, 0.0, rm)
    rho_pool = [_INF, params.goal_tol_m, math.nextafter(params.goal_tol_m, _INF), 0.02, 0.3, 1.0, 3.0, 10.0]
    half = params.sector_width_rad / 2
    xi_pool = [0.0, -0.0, 1e-300, -1e-300, math.pi, -math.pi, half, -half, 1.0, -1.0]
    if domain == "double":
        rho_pool += [math.nan, -1.0, -_INF]
        xi_pool += [math.nan, _INF, -_INF, 10.0, -10.0]
    rho = np.where(rng.random(rows) < 0.5, rng.choice(rho_pool, rows), rng.uniform(0.0, 5.0, rows))
    # Free space toward a goal nearer than the lookahead: the tightest arcs, where |omega| is largest.
    near_goal = slice(rows // 8, rows // 2)
    d[near_goal] = rm
    rho[near_goal] = np.exp(rng.uniform(math.log(params.goal_tol_m or 1e-3), math.log(params.lookahead_m), rows // 2 - rows // 8))
    xi = np.where(rng.random(rows) < 0.3, rng.choice(xi_pool, rows), rng.uniform(-math.pi, math.pi, rows))
    return d, rho, xi


_Sampled = tuple[tuple[float, ...], float, float, CommandReplay]


def _sampled(program: _Program, forbid: Forbid, domain: str, seed: int) -> _Sampled | None:
    d, rho, xi = _sample(program, domain, seed)
    j, _ = program.judge(forbid, d, rho, xi)
    # The numpy form's verdict picks candidates; the scalar form is tried on the rest too (it may differ).
    order = list(np.flatnonzero(j.violated)) + list(np.flatnonzero(j.premise & ~j.violated))[:256]
    for row in order:
        ranges, r, x = tuple(float(a) for a in d[row]), float(rho[row]), float(xi[row])
        rec = program.replay(forbid, ranges, r, x)
        if rec is not None:
            return ranges, r, x, rec
    return None


# ---- z3: the lazily exact arithmetic -------------------------------------------------------------


def _is_const(x: z3.ExprRef) -> bool:
    return z3.is_fp_value(x)


class _Lazy(DoubleArithmetic):
    """DoubleArithmetic whose products, quotients and libm calls of non-constant operands are fresh
    doubles with facts true of IEEE-754 (and of libm within an ulp); constants are folded exactly."""

    def __init__(
        self, point: DoublePoint, values: dict[str, float], flavour: str, distances: Sequence[z3.FPRef], pairwise: bool
    ) -> None:
        super().__init__(point, values, flavour)
        self.distances = distances
        self.pairwise = pairwise  # the monotonicity facts between products (many: only where a bound needs them)
        self.ops: list[tuple[str, tuple[z3.FPRef, ...], z3.FPRef]] = []
        self._memo: dict[tuple[str, tuple[int, ...]], z3.FPRef] = {}
        self._facts: dict[int, list[z3.BoolRef]] = {}  # by the fresh result's id: its IEEE facts

    def _fact(self, r: z3.FPRef, facts: Sequence[z3.BoolRef]) -> None:
        self._facts.setdefault(r.get_id(), []).extend(facts)

    def cone(self, roots: Sequence[z3.ExprRef]) -> tuple[list[z3.BoolRef], list[tuple[str, tuple[z3.FPRef, ...], z3.FPRef]]]:
        """The facts and operations of the fresh results ``roots`` depend on (through the facts
        of each, which name its operands). Leaving the others out is sound: they only constrain
        results the question never mentions, and each is satisfiable by the true IEEE value."""
        seen: set[int] = set()
        todo = [x for root in roots for x in _constants(root)]
        facts: list[z3.BoolRef] = []
        while todo:
            x = todo.pop()
            if x.get_id() in seen:
                continue
            seen.add(x.get_id())
            for f in self._facts.get(x.get_id(), ()):
                facts.append(f)
                todo += _constants(f)
        return facts, [op for op in self.ops if op[2].get_id() in seen]

    def dist(self, i: int) -> z3.FPRef:
        return self.distances[i]

    def _fresh(self, op: str, args: tuple[z3.FPRef, ...]) -> tuple[z3.FPRef, bool]:
        key = (op, tuple(a.get_id() for a in args))
        if key in self._memo:
            return self._memo[key], False
        r = z3.FP(f"{op}!{len(self._memo)}", F64)
        self._memo[key] = r
        self.ops.append((op, args, r))
        return r, True

    def add(self, a: z3.FPRef, b: z3.FPRef) -> z3.FPRef:
        if _is_const(a) and _is_const(b):
            return fp(_evaluate("add", self.flavour, [to_float(a), to_float(b)]))
        r, new = self._fresh("add", (a, b))
        if new:
            self._fact(r, sum_facts(a, b, r))
        return r

    def sub(self, a: z3.FPRef, b: z3.FPRef) -> z3.FPRef:
        return self.add(a, z3.simplify(z3.fpNeg(b)))  # a - b is a + (-b) in IEEE, rounding included

    def mul(self, a: z3.FPRef, b: z3.FPRef) -> z3.FPRef:
        if _is_const(a) and _is_const(b):
            return fp(to_float(a) * to_float(b))
        r, new = self._fresh("mul", (a, b))
        if new:
            self._fact(r, product_facts(a, b, r))
            if self.pairwise:
                self._monotone(r, a, b)
        return r

    def div(self, a: z3.FPRef, b: z3.FPRef) -> z3.FPRef:
        if _is_const(a) and _is_const(b):
            return fp(_ieee_div(to_float(a), to_float(b)))
        r, new = self._fresh("div", (a, b))
        if new:
            self._fact(r, quotient_facts(a, b, r))
        return r

    def _monotone(self, r: z3.FPRef, a: z3.FPRef, b: z3.FPRef) -> None:
        # Rounding is monotone and symmetric: |a| = |a'| and |b| <= |b'| give |ab| <= |a'b'|.
        for op, args, r2 in self.ops:
            # Only against a product with a constant factor (a bound such as mu * v_max): all pairs
            # would be quadratic in the products, and z3 slows down well before it needs them.
            if op != "mul" or r2 is r or not (any(_is_const(x) for x in args) or _is_const(a) or _is_const(b)):
                continue
            a2, b2 = args
            for x, y, x2, y2 in ((a, b, a2, b2), (b, a, a2, b2), (a, b, b2, a2), (b, a, b2, a2)):
                same = z3.fpEQ(z3.fpAbs(x), z3.fpAbs(x2))
                fine = z3.Not(z3.Or(z3.fpIsNaN(x), z3.fpIsNaN(y), z3.fpIsNaN(y2), z3.fpIsInf(x)))
                pair = [
                    z3.Implies(z3.And(fine, same, z3.fpLEQ(z3.fpAbs(y), z3.fpAbs(y2))), z3.fpLEQ(z3.fpAbs(r), z3.fpAbs(r2))),
                    z3.Implies(z3.And(fine, same, z3.fpLEQ(z3.fpAbs(y2), z3.fpAbs(y))), z3.fpLEQ(z3.fpAbs(r2), z3.fpAbs(r))),
                ]
                self._fact(r, pair)
                self._fact(r2, pair)

    def call(self, name: str, args: Sequence[z3.FPRef]) -> z3.FPRef:
        if all(_is_const(a) for a in args):
            return fp(_libm(name, self.flavour, [to_float(a) for a in args]))
        r, new = self._fresh(name, tuple(args))
        if new:
            self._fact(r, libm_facts(name, tuple(args), r))
        return r

    def refine(self, model: z3.ModelRef, ops: Sequence[tuple[str, tuple[z3.FPRef, ...], z3.FPRef]]) -> list[z3.BoolRef]:
        """The true value of each of ``ops`` at the model's operands, where the model is wrong."""
        out = []
        for op, args, r in ops:
            vals = [to_float(model.eval(a, model_completion=True)) for a in args]
            true = _evaluate(op, self.flavour, vals)
            got = to_float(model.eval(r, model_completion=True))
            if _same_double(got, true):
                continue
            at = z3.And([_is(a, x) for a, x in zip(args, vals)])
            out.append(z3.Implies(at, _is(r, true)))
        return out


def _constants(e: z3.ExprRef) -> list[z3.ExprRef]:
    """The uninterpreted constants (inputs and fresh results) in ``e``."""
    out, seen, todo = [], set(), [e]
    while todo:
        x = todo.pop()
        if x.get_id() in seen:
            continue
        seen.add(x.get_id())
        if z3.is_const(x) and x.decl().kind() == z3.Z3_OP_UNINTERPRETED:
            out.append(x)
        todo += x.children()
    return out


#: One case of a formula: the If conditions it assumes (by id, with their truth) and the guards
#: and If-free formula they leave.
_Case = tuple[dict[int, bool], tuple[z3.BoolRef, ...], z3.ExprRef]

#: More cases than this and a question is asked whole (the split would cost more than it saves).
MAX_CASES = 256


def cases(e: z3.ExprRef) -> list[tuple[z3.BoolRef, ...]] | None:
    """``e`` split at its If-then-else nodes into cases, each as the conjunction (a tuple) of its
    guards (the If conditions, whole) and the formula left with those branches taken; a case z3's
    simplifier finds false is left out, so [] means ``e`` is unsatisfiable. The cases'
    disjunction is equivalent to ``e`` (a condition met twice takes one truth value per case).
    None when there are more than MAX_CASES."""
    has_if: dict[int, bool] = {}

    def ite_in(x: z3.ExprRef) -> bool:
        k = x.get_id()
        if k not in has_if:
            has_if[k] = z3.is_app_of(x, z3.Z3_OP_ITE) or any(ite_in(c) for c in x.children())
        return has_if[k]

    class _TooMany(Exception):
        pass

    count = [0]

    def split(x: z3.ExprRef, assign: dict[int, bool], guards: tuple[z3.BoolRef, ...]) -> list[_Case]:
        if not ite_in(x):
            return [(assign, guards, x)]
        if z3.is_app_of(x, z3.Z3_OP_ITE):
            # The condition stays whole (a guard): splitting the minima's If chains inside it
            # would multiply cases without telling the branches of the command apart.
            c, k = x.arg(0), x.arg(0).get_id()
            if k in assign:
                return split(x.arg(1) if assign[k] else x.arg(2), assign, guards)
            out: list[_Case] = []
            for truth in (True, False):
                lit = c if truth else z3.Not(c)
                out += split(x.arg(1) if truth else x.arg(2), {**assign, k: truth}, (*guards, lit))
            count[0] += len(out)
            if count[0] > 64 * MAX_CASES:
                raise _TooMany
            return out
        partial: list[tuple[dict[int, bool], tuple[z3.BoolRef, ...], list[z3.ExprRef]]] = [(assign, guards, [])]
        for child in x.children():
            partial = [(a2, g2, [*vals, cv]) for a, g, vals in partial for a2, g2, cv in split(child, a, g)]
            if len(partial) > 64 * MAX_CASES:
                raise _TooMany
        return [(a, g, x.decl()(*vals)) for a, g, vals in partial]

    try:
        found = split(e, {}, ())
    except _TooMany:
        return None
    out = []
    for assign, guards, formula in found:
        # A guard may hold an If whose condition the case decides later: take that branch.
        conj = (*(_resolved(g, assign) for g in guards), formula)
        if not z3.is_false(z3.simplify(z3.And(*conj))):
            out.append(conj)
    return out if len(out) <= MAX_CASES else None


def _resolved(e: z3.ExprRef, assign: dict[int, bool]) -> z3.ExprRef:
    """``e`` with every If whose condition ``assign`` decides replaced by the branch taken."""
    memo: dict[int, z3.ExprRef] = {}

    def go(x: z3.ExprRef) -> z3.ExprRef:
        k = x.get_id()
        if k not in memo:
            if z3.is_app_of(x, z3.Z3_OP_ITE) and x.arg(0).get_id() in assign:
                memo[k] = go(x.arg(1) if assign[x.arg(0).get_id()] else x.arg(2))
            elif x.num_args() == 0:
                memo[k] = x
            else:
                kids = [go(c) for c in x.children()]
                same = all(a.eq(b) for a, b in zip(kids, x.children()))
                memo[k] = x if same else x.decl()(*kids)
        return memo[k]

    return go(e)


def _same_double(a: float, b: float) -> bool:
    return (math.isnan(a) and math.isnan(b)) or struct.pack("<d", a) == struct.pack("<d", b)


def _is(x: z3.FPRef, value: float) -> z3.BoolRef:
    return z3.fpIsNaN(x) if math.isnan(value) else x == fp(value)


def _ieee_div(a: float, b: float) -> float:
    with np.errstate(all="ignore"):
        return float(np.float64(a) / np.float64(b))


def _libm(name: str, flavour: str, args: Sequence[float]) -> float:
    """The value the form computes: ``math`` (NaN off the finite doubles) in the scalar form, numpy's otherwise."""
    with np.errstate(all="ignore"):
        if flavour == "numpy":
            f = {"tan": np.tan, "cos": np.cos, "sin": np.sin, "atan2": np.arctan2}[name]
            return float(f(*[np.float64(a) for a in args]))
    if name == "atan2":
        return math.atan2(args[0], args[1])
    x = args[0]
    return {"tan": math.tan, "cos": math.cos, "sin": math.sin}[name](x) if math.isfinite(x) else math.nan


def _evaluate(op: str, flavour: str, vals: Sequence[float]) -> float:
    if op == "add":
        with np.errstate(all="ignore"):
            return float(np.float64(vals[0]) + np.float64(vals[1]))
    if op == "mul":
        with np.errstate(all="ignore"):
            return float(np.float64(vals[0]) * np.float64(vals[1]))
    if op == "div":
        return _ieee_div(vals[0], vals[1])
    return _libm(op, flavour, vals)


# ---- one question --------------------------------------------------------------------------------


@dataclass(frozen=True)
class _Found:
    ranges: tuple[float, ...]
    rho: float
    xi: float
    replay: CommandReplay
    state: str


class _Asker:
    """The z3 side of one property at one configuration."""

    def __init__(self, program: _Program, prop: CommandProperty, budget: Budget) -> None:
        self.program = program
        self.prop = prop
        self.budget = budget
        self.last = budget  # the budget of the last check: what ran out when it gave no answer
        self.params = program.params
        self.z3face = Z3Atoms(program.params)
        self.check_s = CHECK_S * max(1.0, (len(program.params.sensors) / _CHECK_SONARS) ** 2)

    def _encoding(self) -> DoubleEncoding:
        return DoubleEncoding(self.params, self.prop.domain)

    def _links(self, enc: DoubleEncoding) -> list[z3.BoolRef]:
        """Where the pipeline's D_i is Eq. 5 as written, the premises' thresholds on d_i are
        thresholds on D_i: for a valid reading, d_i < t_i(c) exactly when D_i < c (monotone)."""
        v = param_values(self.params)
        dists = (zone_m(self.params), v["op1_m"], v["op2_m"], self.params.threshold_m)
        out = []
        for i, e in enumerate(self.program.pipe.distances):
            if e != eq5_distance(self.params, i):
                continue
            x, D = enc.point.d[i], enc.point.D[i]
            for c in dists:
                t = threshold_reading(self.params, i, c)
                out.append(z3.Implies(self.z3face.valid(x), z3.fpLT(x, fp(t)) == z3.fpLT(D, fp(c))))
        return out

    def _distances(self, enc: DoubleEncoding, arith: DoubleArithmetic) -> list[z3.FPRef]:
        """D_i of the pipeline: the abstract D_i where it is Eq. 5 as written, its own term otherwise."""
        out = []
        for i, e in enumerate(self.program.pipe.distances):
            out.append(enc.point.D[i] if e == eq5_distance(self.params, i) else expr_term(e, arith))
        return out

    def _check(self, s: z3.Solver) -> z3.CheckSatResult | None:
        self.last = self.budget.part(self.check_s)
        return self.last.check(s)

    def ask(self, forbid: Forbid, flavour: str) -> tuple[str, _Found | None, str]:
        """("absent" | "found" | "unknown", witness, note) for one question in one form."""
        enc = self._encoding()
        p = enc.point
        distances = self._distances(enc, DoubleArithmetic(p, enc.values, flavour))

        scaled = forbid.violation == "v-over-scaled"

        def terms() -> tuple[_Lazy, TreeTerm]:
            # A fresh arithmetic per state: only that state's operations (and their facts) go in.
            arith = _Lazy(p, enc.values, flavour, distances, pairwise=scaled)
            return arith, TreeTerm(self.program.pipe.tree, arith)

        cons = list(enc.constraints()) + self._links(enc)
        if self.prop.domain != "double":
            cons += [z3.Not(z3.fpIsNaN(p.xi)), z3.fpLEQ(z3.fpAbs(p.xi), fp(math.pi))]
        premise = [self.z3face.premise(a, Point(p.d, p.rho, p.xi)) for a in forbid.premise if a != "pause"]
        states = [State.Pause] if "pause" in forbid.premise else list(State)
        if scaled and any(e != eq5_distance(self.params, i) for i, e in enumerate(self.program.pipe.distances)):
            return "unknown", None, "the pipeline's D_i are not Eq. 5 as written (no reference to bound the speed by)"
        # Each state's violation, split at its If-then-else nodes (the limiter, the law's branches,
        # the stops): the cases z3's simplifier refutes need no solver; the rest are asked as one
        # disjunction, with the IEEE facts of only the operations they depend on.
        bad: dict[State, tuple[_Lazy, z3.BoolRef]] = {}
        for state in states:
            arith, term = terms()
            cmd = self.program.pipe.command(state)
            v, w = term.expr(cmd.v), term.expr(cmd.omega)
            b = z3.simplify(self.z3face.violation(forbid.violation, v, w, p.xi, self._bound(term) if scaled else None))
            split = None if z3.is_false(b) else cases(b)
            if split is not None:
                b = z3.Or([z3.And(*conj) for conj in split])
            if not z3.is_false(b) and split != []:
                bad[state] = (arith, b)
        if not bad:
            return "absent", None, ""
        tree = terms()[1]
        # One question first: can the premise let the tree pick any state whose command might offend?
        s = z3.Solver()
        s.add(*cons, *premise, z3.Or([tree.is_state(st) for st in bad]))
        r = self._check(s)
        if r == z3.unsat:
            return "absent", None, ""
        notes: list[str] = []
        for state, (arith, b) in bad.items():
            facts, ops = arith.cone([b])
            s = z3.Solver()
            s.add(*cons, *premise, tree.is_state(state), b, *facts)
            status, found, note = self._refine(s, forbid, enc, arith, ops, state)
            if status == "found":
                return status, found, ""
            if status == "unknown":
                notes.append(f"{state.value}: {note}")
        return ("unknown", None, "; ".join(notes)) if notes else ("absent", None, "")

    def _bound(self, term: TreeTerm) -> z3.FPRef:
        """v_max * min(1, D / d-bar_min) over the D_i (the reference ones: the caller checks), as a term."""
        q = quantities(regions(self.params))
        dbar = Param("dmin_bar_m")
        mu: Expr = Select(ge(q.Dmin, dbar), Const(1.0), Div(q.Dmin, dbar))
        return term.expr(Mul(mu, Param("v_max_mps")))

    def _refine(
        self,
        s: z3.Solver,
        forbid: Forbid,
        enc: DoubleEncoding,
        arith: _Lazy,
        ops: Sequence[tuple[str, tuple[z3.FPRef, ...], z3.FPRef]],
        state: State,
    ) -> tuple[str, _Found | None, str]:
        search = Search()
        for _ in range(ROUNDS):
            r = self._check(s)
            if r == z3.unsat and search.narrowed:
                return "unknown", None, "no replaying witness in the narrowed search"
            if r == z3.unsat:
                return "absent", None, ""
            if r != z3.sat:
                return "unknown", None, self.last.why(None if r is None else s)
            m = s.model()
            found = self._replayed(forbid, enc, m, state, search)
            if found is not None:
                return "found", found, ""
            _, refine = enc.concretize(m, search)
            more = refine + arith.refine(m, ops)
            if not more:
                return "unknown", None, "a model that does not replay and nothing left to refine"
            s.add(*more)
        return "unknown", None, f"no replaying witness after {ROUNDS} refinements"

    def _replayed(
        self, forbid: Forbid, enc: DoubleEncoding, m: z3.ModelRef, state: State, search: Search | None = None
    ) -> _Found | None:
        w, _ = enc.concretize(m, search or Search())
        if w is None:
            return None
        xi = to_float(m.eval(enc.point.xi, model_completion=True))
        rec = self.program.replay(forbid, w.ranges, w.rho, xi)
        return None if rec is None else _Found(w.ranges, w.rho, xi, rec, state.value)


def _seed(text: str) -> int:
    return sum((i + 1) * ord(c) for i, c in enumerate(text))


# ---- which properties apply to a configuration ---------------------------------------------------


def not_applicable(config: Config) -> dict[str, str]:
    """Catalogue property id -> why it does not apply to ``config`` (the others apply).

    A built-in variant gets the properties the catalogue states for it. A user's controller (a
    tree file, any velocity law, a plugin's included) gets every property whose assumptions its
    robot meets: the premises' thresholds on raw readings need each sensor's Eq. 5 monotone, and
    CMD-NO-REVERSE-WHEN-CLEAR's reason (reversing drives into space no sonar watches) needs an
    array with no sonar looking behind the robot."""
    if config.variant in VARIANTS:
        stated = {p.id for p in command_properties_for(config.variant)}
        return {p.id: f"the catalogue states it for {', '.join(p.variants)} only" for p in CATALOGUE if p.id not in stated}
    params = config.params
    bent = [i for i in range(len(params.sensors)) if not monotone(params, i)]
    if bent:
        why = f"Eq. 5 of sonar(s) {bent} is not monotone in the reading: the premises' thresholds on raw readings are undefined"
        return {p.id: why for p in CATALOGUE}
    rear = [i for i, s in enumerate(params.sensors.sonars) if abs(s.delta_rad) > math.pi / 2 + params.sector_tol_rad]
    if rear:
        why = (
            f"its reason is that reversing drives into space no sonar watches, and sonar(s) {rear} look behind the robot "
            "(|delta| > pi/2): the tree may back up on what they see"
        )
        return {"CMD-NO-REVERSE-WHEN-CLEAR": why}
    return {}


def command_properties(config: Config) -> list[CommandProperty]:
    """The command-level properties that apply to ``config``, in catalogue order."""
    skip = not_applicable(config)
    return [p for p in CATALOGUE if p.id not in skip]


def decide_command(prop: CommandProperty, pipe: Pipeline, params: Params, budget_s: float) -> Outcome:
    """Decide ``prop`` for ``pipe`` compiled at ``params`` within ``budget_s``."""
    budget = Budget(min(budget_s, PROPERTY_S))
    if not all(monotone(params, i) for i in range(len(params.sensors))):
        return Outcome(Verdict.error, message="a sensor's Eq. 5 is not monotone: the premises' thresholds are undefined")
    program = _Program(pipe, params, compile_pipeline(pipe, params), NumpyAtoms(params))
    flavours = ("python",) if prop.domain == "sonar" else ("python", "numpy")
    asker = _Asker(program, prop, budget)
    label = prop.label
    details = SmtDetails(questions=len(prop.forbids), semantics=("double",), claim=label.claim, claim_reason=label.reason)
    unknown: list[str] = []
    for forbid in prop.forbids:  # the sample first: it is cheap, and a witness there ends the search
        hit = _sampled(program, forbid, prop.domain, _seed(prop.id + forbid.label))
        if hit is not None:
            ranges, rho, xi, rec = hit
            return _refuted(forbid, ranges, rho, xi, rec, "sampling", details)
    for forbid in prop.forbids:
        for flavour in flavours:
            status, found, note = asker.ask(forbid, flavour)
            if status == "found":
                assert found is not None
                return _refuted(forbid, found.ranges, found.rho, found.xi, found.replay, f"z3 ({flavour} min)", details)
            if status == "unknown":
                unknown.append(f"{forbid.label} ({flavour} min): {note}")
    if unknown:
        return Outcome(Verdict.unknown, message="; ".join(unknown), details=details)
    return Outcome(
        Verdict.proved,
        message=f"unsat in IEEE doubles for every state ({len(prop.forbids)} question(s), {len(flavours)} form(s))",
        details=details,
    )


def _refuted(
    forbid: Forbid, ranges: tuple[float, ...], rho: float, xi: float, rec: CommandReplay, how: str, details: SmtDetails
) -> Outcome:
    rec = replace(rec, found_by=how)
    behaviour = Behaviour(rec.scalar_state, rec.scalar_leaf, claim=forbid.label)
    witness = SmtWitness(Inputs(ranges, rho), behaviour, "double", command=rec)
    forms = " and ".join(rec.violated_by)
    msg = (
        f"{forbid.label}: {forbid.violation} (found by {how}), replayed on the {forms} form: "
        f"(v, omega) = ({rec.scalar_v_mps!r}, {rec.scalar_omega_radps!r}) scalar, "
        f"({rec.numpy_v_mps!r}, {rec.numpy_omega_radps!r}) numpy"
    )
    return Outcome(Verdict.refuted, witness, msg, details)


__all__ = ["command_properties", "decide_command", "not_applicable"]
