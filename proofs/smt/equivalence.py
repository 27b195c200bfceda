"""Translation validation: the generated controller code proved equal to the z3 pipeline model.

IMPL-CONTROLLER-EQUIV-SCALAR and -NUMPY prove, for every IEEE double of each raw reading d_i, of
rho and of xi, that the code computes the same (state, v, omega) as the z3 model of the one-source
pipeline (``proofs.smt.doubles.pipeline_terms``, built from ``spec.pipeline`` through the z3
algebra), and that the code raises on no input. The code's terms come from the code itself: the
scalar form's exact source text symbolically executed (``proofs.smt.interpret``), the numpy form's
closures run on a one-row symbolic batch through the operator layer (``proofs.smt.numpy_ops``).

"Same" is bitwise with NaN equal to NaN (z3's one NaN; payloads are not modelled); -0.0 and 0.0
differ. tan, cos, sin and atan2 are the same uninterpreted functions on both sides: the claim
holds for every implementation of them, the form's own kernels included (numpy's tan is not
math's in the last bit on every platform). Each question is a z3 query with the remaining budget
as its timeout; a sat answer is replayed through the code and through the model's terms
evaluated at the input (trig by the form's own kernels) before it is a refutation.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
import z3

from nav_impl.compile import CompiledPipeline, make_batch
from proofs.obligation import Outcome
from proofs.records import Distinguishing, Equivalence, EquivQuery, Output, SmtDetails, SmtWitness
from proofs.results import Verdict
from proofs.smt.budget import Budget
from proofs.smt.claims import Search
from proofs.smt.doubles import DoubleArithmetic, DoubleEncoding, PipelineTerms, fp, pipeline_terms, to_float
from proofs.smt.image import distance
from proofs.smt.interpret import HELPERS, NotTheRunningCode, UnsupportedCode, helper_proved, run_source
from proofs.smt.numpy_ops import Z3NumpyOps, map_ints
from proofs.smt.term import TreeTerm
from spec.derived import param_values
from spec.params import Params
from spec.pipeline import Pipeline
from spec.rules import State

FORMS = ("scalar", "numpy")
OUTPUTS = ("state", "v", "omega", "raises")
EQUALITY = "bitwise, NaN equal to NaN, -0.0 distinct from 0.0"
DOMAIN = (
    "every IEEE double for each raw reading d_i, rho, xi and memory slot of a stateful controller "
    "(NaN, +-inf, -0.0, subnormals included)"
)
ASSUMPTIONS = (
    "tan, cos, sin and atan2 are uninterpreted and shared with the model: proved for every implementation "
    "of them (numpy's kernels may differ from math's in the last bit; each form is compared with the model "
    "evaluated with its own kernels)",
    "tan, cos and sin of +-inf and NaN are NaN (IEEE 754 9.2, C99 F.9.1)",
    "math.sqrt is IEEE's correctly rounded square root; float arithmetic is IEEE binary64, round to nearest even",
)
#: Refinement rounds (true D_i of the chosen readings, trig pinned to the form's kernels) per question.
MAX_ROUNDS = 40
#: Budget of one check that two terms agree once their shared subterms are cut (seconds).
MODULO_SHARED_S = 5.0


def outputs(pipe: Pipeline) -> tuple[str, ...]:
    """What is compared for ``pipe``: ``OUTPUTS``, then each memory slot's next value."""
    return (*OUTPUTS, *(f"memory[{i}]" for i in range(len(pipe.memory))))


def _slot(output: str) -> int | None:
    """The memory slot an output names (``memory[i]``), else None."""
    return int(output[7:-1]) if output.startswith("memory[") else None


@dataclass(frozen=True)
class CodeTerms:
    """The code's outputs as z3 terms over the model's inputs, and when it raises."""

    state: z3.ArithRef
    v: z3.FPRef
    omega: z3.FPRef
    raises: z3.BoolRef
    memory: tuple[z3.FPRef, ...] = ()  # what a stateful controller remembers next

    def output(self, name: str) -> z3.ExprRef:
        """The term of one of ``outputs(pipe)``."""
        i = _slot(name)
        if i is not None:
            return self.memory[i]
        return {"state": self.state, "v": self.v, "omega": self.omega, "raises": self.raises}[name]


def _model_term(model: PipelineTerms, output: str) -> z3.ExprRef:
    i = _slot(output)
    return model.next_memory[i] if i is not None else getattr(model, output)


def scalar_terms(cp: CompiledPipeline, model: PipelineTerms) -> CodeTerms:
    """The scalar form's outputs: its source interpreted; the state through its leaf table."""
    p = model.point
    m = len(model.memory)
    args = [tuple(p.d), p.rho, p.xi, *((tuple(model.memory),) if m else ())]
    run = run_source(cp.source, cp.scalar, args)
    out = run.value
    if not (isinstance(out, tuple) and len(out) == 4 and isinstance(out[3], tuple) and len(out[3]) == 2 + m):
        raise UnsupportedCode(f"returns={type(out).__name__!r}: expected (leaf, invalid, reported, (v, omega, *memory))")
    leaf, _, _, (v, w, *nxt) = out
    codes = [s.code for s in cp.tree.leaf_states]
    leaf = z3.IntVal(leaf) if isinstance(leaf, int) else leaf
    state = map_ints(leaf, lambda i: codes[i] if 0 <= i < len(codes) else -1)
    return CodeTerms(state, v, w, run.raises, tuple(nxt))


def numpy_terms(cp: CompiledPipeline, model: PipelineTerms) -> CodeTerms:
    """The numpy form's outputs: its closures run on a one-row symbolic batch."""
    p = model.point
    ops = Z3NumpyOps()
    b = make_batch(tuple(p.d), p.rho, p.xi, len(p.d), ops, m=tuple(model.memory) if model.memory else None)
    run = cp.evaluate(b)
    state = ops.take(cp.tree.leaf_codes, run.leaf)[0]  # type: ignore[arg-type]
    v, w = run.v_mps[0], run.omega_radps[0]
    nxt = tuple(col[0] for col in run.memory) if run.memory is not None else ()
    # D_i is a cut point: the numpy form's np.minimum(sqrt, R_th) is proved equal to the model's
    # min(sqrt, R_th) for every double in place of the square root, then replaced by it.
    pairs = []
    for i, Dm in enumerate(p.D):
        Dc = b.named.get(("D", i))
        if Dc is not None and not z3.eq(Dc, Dm) and _equal_modulo_shared(Dc, Dm):
            pairs.append((Dc, Dm))
    sub: Callable[[z3.ExprRef], z3.ExprRef] = (lambda t: z3.substitute(t, *pairs)) if pairs else (lambda t: t)
    raises = z3.Or(ops.raises) if ops.raises else z3.BoolVal(False)
    return CodeTerms(sub(state), sub(v), sub(w), sub(raises), tuple(sub(x) for x in nxt))


def _subterms(t: z3.ExprRef, out: dict[int, z3.ExprRef]) -> None:
    stack = [t]
    while stack:
        x = stack.pop()
        if x.get_id() not in out:
            out[x.get_id()] = x
            stack.extend(x.children())


_SWAPPED = {z3.Z3_OP_FPA_GE: z3.fpLEQ, z3.Z3_OP_FPA_GT: z3.fpLT}


def normalize(term: z3.ExprRef) -> z3.ExprRef:
    """``term`` with every a >= b written b <= a and a > b written b < a (IEEE identities, NaN
    included), so that the code's comparisons and the model's meet as the same terms."""
    done: dict[int, z3.ExprRef] = {}
    stack: list[tuple[z3.ExprRef, bool]] = [(term, False)]
    while stack:
        x, ready = stack.pop()
        if x.get_id() in done:
            continue
        kids = x.children() if z3.is_app(x) else []
        if not ready and kids:
            stack.append((x, True))
            stack.extend((k, False) for k in kids if k.get_id() not in done)
            continue
        new = [done[k.get_id()] for k in kids]
        kind = x.decl().kind() if z3.is_app(x) else None
        if kind in _SWAPPED:
            done[x.get_id()] = _SWAPPED[kind](new[1], new[0])
        elif any(not z3.eq(a, b) for a, b in zip(new, kids)):
            done[x.get_id()] = x.decl()(*new)
        else:
            done[x.get_id()] = x
    return done[term.get_id()]


def _is_value(x: z3.ExprRef) -> bool:
    """A numeral, a rounding mode or a truth value: an interpreted constant."""
    return z3.is_app(x) and x.num_args() == 0 and x.decl().kind() != z3.Z3_OP_UNINTERPRETED


def _equal_modulo_shared(a: z3.ExprRef, b: z3.ExprRef) -> bool:
    """Whether a == b holds with their maximal common non-constant subterms replaced by fresh
    variables (sound: what holds for every value holds for those terms)."""
    inside: dict[int, z3.ExprRef] = {}
    _subterms(b, inside)
    shared: dict[int, z3.ExprRef] = {}
    stack = [a]
    while stack:
        x = stack.pop()
        if x.get_id() in inside and not _is_value(x):
            shared[x.get_id()] = x  # common to both: abstracted, not entered
        else:
            stack.extend(x.children())
    pairs = [(x, z3.FreshConst(x.sort(), "cut")) for x in shared.values()]
    claim = z3.substitute(a == b, *pairs) if pairs else a == b
    s = z3.Solver()
    s.add(z3.Not(claim))
    return bool(Budget(MODULO_SHARED_S).check(s) == z3.unsat)


def _leaf_substitutions(pipe: Pipeline, params: Params, model: PipelineTerms, flavour: str) -> list[tuple[str, list]]:
    """For each leaf of the model's tree: its path and the (branch condition, truth) pairs on it."""
    term = TreeTerm(pipe.tree, DoubleArithmetic(model.point, param_values(params), flavour))
    out = []
    for path, _, cond in term.leaf_conditions():
        parts = cond.children() if z3.is_and(cond) else ([] if z3.is_true(cond) else [cond])
        subs = [(normalize(c.arg(0)), z3.BoolVal(False)) if z3.is_not(c) else (normalize(c), z3.BoolVal(True)) for c in parts]
        out.append((path, subs))
    return out


# ---- replay ------------------------------------------------------------------------------------------


def _kernels(form: str) -> dict[str, Callable[..., float]]:
    def finite_only(f: Callable[[float], float]) -> Callable[[float], float]:
        return lambda x: f(x) if math.isfinite(x) else math.nan

    if form == "scalar":
        return {
            "fp_tan": finite_only(math.tan),
            "fp_cos": finite_only(math.cos),
            "fp_sin": finite_only(math.sin),
            "fp_atan2": math.atan2,
        }
    with np.errstate(all="ignore"):
        return {
            "fp_tan": lambda x: float(np.tan(np.float64(x))),
            "fp_cos": lambda x: float(np.cos(np.float64(x))),
            "fp_sin": lambda x: float(np.sin(np.float64(x))),
            "fp_atan2": lambda y, x: float(np.arctan2(np.float64(y), np.float64(x))),
        }


def _evaluate(term: z3.ExprRef, pairs: list, kernels: dict[str, Callable[..., float]], pins: list[z3.BoolRef]) -> z3.ExprRef:
    """``term`` at concrete inputs, every uninterpreted function applied by its kernel (its
    ground values collected in ``pins``), simplified to a value by z3's own arithmetic."""
    t = z3.simplify(z3.substitute(term, *pairs))
    for _ in range(10_000):
        if _is_value(t) or z3.is_true(t) or z3.is_false(t):
            return t
        apps: dict[int, z3.ExprRef] = {}
        _subterms(t, apps)
        ready = [
            x
            for x in apps.values()
            if z3.is_app(x) and x.decl().name() in kernels and all(z3.is_fp_value(c) for c in x.children())
        ]
        if not ready:
            return t
        sub = []
        for x in ready:
            with np.errstate(all="ignore"):
                value = kernels[x.decl().name()](*(to_float(c) for c in x.children()))
            sub.append((x, fp(value)))
            pins.append(x == fp(value))
        t = z3.simplify(z3.substitute(t, *sub))
    return t


def _model_output(model: PipelineTerms, pairs: list, form: str, pins: list[z3.BoolRef]) -> Output:
    k = _kernels(form)
    state = _evaluate(model.state, pairs, k, pins)
    v, w = _evaluate(model.v, pairs, k, pins), _evaluate(model.omega, pairs, k, pins)
    nxt = [_evaluate(x, pairs, k, pins) for x in model.next_memory]
    if not (z3.is_int_value(state) and z3.is_fp_value(v) and z3.is_fp_value(w) and all(z3.is_fp_value(x) for x in nxt)):
        return Output("?", math.nan, math.nan, error="the model's terms did not evaluate to values")
    memory = tuple(to_float(x) for x in nxt)
    return Output(State.from_code(state.as_long()).value, to_float(v), to_float(w), memory=memory)


def _code_output(cp: CompiledPipeline, form: str, d: Sequence[float], rho: float, xi: float, memory: Sequence[float]) -> Output:
    mem = tuple(memory) or None
    try:
        if form == "scalar":
            r = cp.run(list(d), rho, xi, mem)
            return Output(cp.tree.leaf_states[r.leaf].value, r.v_mps, r.omega_radps, memory=r.memory)
        b = cp.batch(np.array([d], dtype=float), np.array([rho]), np.array([xi]), None if mem is None else np.array([mem]))
        nxt = tuple(float(x) for x in b.memory[0]) if b.memory is not None else ()
        return Output(cp.tree.leaf_states[int(b.leaf[0])].value, float(b.v_mps[0]), float(b.omega_radps[0]), memory=nxt)
    except Exception as e:  # the code raising is a difference from the model, which never raises
        return Output("", math.nan, math.nan, error=f"{type(e).__name__}: {e}")


def _same(a: float, b: float) -> bool:
    return (math.isnan(a) and math.isnan(b)) or (a == b and math.copysign(1.0, a) == math.copysign(1.0, b))


def _differs(code: Output, model: Output) -> str:
    if code.error:
        return "raises"
    if code.state != model.state:
        return "state"
    if not _same(code.v_mps, model.v_mps):
        return "v"
    if not _same(code.omega_radps, model.omega_radps):
        return "omega"
    for i, (a, b) in enumerate(zip(code.memory, model.memory)):
        if not _same(a, b):
            return f"memory[{i}]"
    return ""


# ---- the obligation's check ---------------------------------------------------------------------------


def validate(form: str, cp: CompiledPipeline, pipe: Pipeline, params: Params, budget_s: float) -> Outcome:
    """Prove the ``form`` of the compiled pipeline ``cp`` equal to the z3 model of ``pipe`` at
    ``params`` within ``budget_s``: proved, refuted with a replayed distinguishing input,
    unknown on a timeout, error when the code cannot be interpreted or a model does not replay."""
    assert form in FORMS, form
    budget = Budget(budget_s)
    t0 = time.monotonic()
    flavour = "python" if form == "scalar" else "numpy"
    model = pipeline_terms(pipe, params, domain="double", flavour=flavour, exact=True)
    try:
        code = (scalar_terms if form == "scalar" else numpy_terms)(cp, model)
    except (UnsupportedCode, NotTheRunningCode) as e:
        return Outcome(Verdict.error, message=f"{form} form not interpretable: {e}")
    build_s = time.monotonic() - t0
    trig = tuple(o for o in ("v", "omega") if _calls_trig(code.output(o)))
    helpers = tuple(sorted(h for h in HELPERS if helper_proved(h)))
    queries: list[EquivQuery] = []

    def details() -> SmtDetails:
        eq = Equivalence(form, EQUALITY, DOMAIN, ASSUMPTIONS, helpers, trig, tuple(queries), round(build_s, 3))
        return SmtDetails(questions=len(queries), semantics=("double",), equivalence=eq)

    leaves = None
    open_: dict[str, list[str]] = {}  # output -> leaves not settled by identity
    for output in outputs(pipe):
        c = code.output(output)
        m = z3.BoolVal(False) if output == "raises" else _model_term(model, output)
        t = time.monotonic()
        if z3.eq(c, m) and _unsat(c == m):
            queries.append(EquivQuery(output, "", "identical", round(time.monotonic() - t, 3)))
            continue
        if leaves is None:
            leaves = _leaf_substitutions(pipe, params, model, flavour)
        c, m = normalize(c), normalize(m)
        for path, subs in leaves:
            t = time.monotonic()
            cs, ms = (z3.simplify(z3.substitute(x, *subs)) if subs else z3.simplify(x) for x in (c, m))
            if z3.eq(cs, ms) and _unsat(cs == ms):
                queries.append(EquivQuery(output, path, "identical", round(time.monotonic() - t, 3)))
            else:
                open_.setdefault(output, []).append(path)
    if not open_:
        n = len(queries)
        msg = f"{form} code equals the z3 model in {_compared(pipe)} and never raises, for every double input ({n} question(s))"
        return Outcome(Verdict.proved, message=msg, details=details())
    search = _Search(form, cp, pipe, params, model, code, flavour)
    unknown: list[str] = []
    for output, paths in open_.items():
        t = time.monotonic()
        answer, found = search.ask(output, paths, budget)
        queries.append(EquivQuery(output, ",".join(paths), answer, round(time.monotonic() - t, 3)))
        if isinstance(found, str):
            return Outcome(Verdict.error, message=f"{output}: {found}", details=details())
        if found is not None:
            msg = f"{form} code differs from the model in {found.output} (replayed through both)"
            return Outcome(Verdict.refuted, SmtWitness(distinguishing=found, semantics="double"), msg, details())
        if answer == "unknown":
            unknown.append(f"{output} at leaves {','.join(paths)}")
    if unknown:
        return Outcome(Verdict.unknown, message="undecided within the budget: " + "; ".join(unknown), details=details())
    n = len(queries)
    msg = f"{form} code equals the z3 model in {_compared(pipe)} and never raises, for every double input ({n} question(s))"
    return Outcome(Verdict.proved, message=msg, details=details())


def _compared(pipe: Pipeline) -> str:
    return "(state, v, omega, next memory)" if pipe.memory else "(state, v, omega)"


def _unsat(claim: z3.BoolRef) -> bool:
    """The solver answers unsat for the negated claim: what a ``proved`` rests on, even where the
    two sides are the same term (then z3 answers at once)."""
    s = z3.Solver()
    s.add(z3.Not(claim))
    return s.check() == z3.unsat


def _same_double(x: z3.FPRef, value: float) -> z3.BoolRef:
    """x is exactly ``value`` (NaN for NaN)."""
    return z3.fpIsNaN(x) if math.isnan(value) else x == fp(value)


def _as_bitvector(t: z3.ExprRef) -> z3.BitVecRef:
    """An If-tree over small int constants as the same tree over 8-bit vectors."""
    if z3.is_int_value(t):
        return z3.BitVecVal(t.as_long() % 256, 8)
    c, a, b = t.children()
    return z3.If(c, _as_bitvector(a), _as_bitvector(b))


def _calls_trig(t: z3.ExprRef) -> bool:
    seen: dict[int, z3.ExprRef] = {}
    _subterms(t, seen)
    return any(z3.is_app(x) and x.decl().name() in ("fp_tan", "fp_cos", "fp_sin", "fp_atan2") for x in seen.values())


class _Search:
    """The questions identity did not settle, asked with D_i abstracted where the code's D_i is
    proved equal to the model's (``proofs.smt.doubles``' sound relation of D_i to its reading, so no
    square root is bit-blasted), each model turned into raw readings and replayed."""

    def __init__(
        self, form: str, cp: CompiledPipeline, pipe: Pipeline, params: Params, model: PipelineTerms, code: CodeTerms, flavour: str
    ) -> None:
        self.form, self.cp, self.model, self.params = form, cp, model, params
        self.enc = DoubleEncoding(params, "double")
        q = self.enc.point
        self.abstract = TreeTerm(pipe.tree, DoubleArithmetic(q, param_values(params), flavour))
        self.pipe = pipe
        # Wherever the code computes the model's D_i term, that term becomes the abstract D_i (a
        # sound over-approximation: every real value satisfies the relation); a D_i the code
        # computes otherwise keeps its own exact operations.
        cut = list(zip(model.point.D, q.D))
        self.code = {o: z3.substitute(code.output(o), *cut) for o in outputs(pipe)}

    def _model_output(self, output: str) -> z3.ExprRef:
        if output == "raises":
            return z3.BoolVal(False)
        if output == "state":
            return self.abstract.state_code()
        i = _slot(output)
        if i is not None:
            return self.abstract.chosen(lambda s: self.pipe.command(s).memory[i])
        return self.abstract.chosen(lambda s: getattr(self.pipe.command(s), output))

    def ask(self, output: str, paths: Sequence[str], budget: Budget) -> tuple[str, Distinguishing | str | None]:
        """unsat, unknown, or sat with a replayed distinguishing input (or why none replays)."""
        c, m = self.code[output], self._model_output(output)
        if output == "state":  # state codes as 8-bit vectors: z3 mixes no integer arithmetic in
            c, m = _as_bitvector(c), _as_bitvector(m)
        differ = c if output == "raises" else z3.Not(c == m)
        s = z3.Solver() if _calls_trig(c) or _calls_trig(m) else z3.SolverFor("QF_FP")
        # Over every input (the leaves identity settled cannot differ, and saying so slows z3).
        s.add(*self.enc.constraints(), differ)
        p, q = self.model.point, self.enc.point
        search = Search()
        for _ in range(MAX_ROUNDS):
            r = budget.check(s)
            if r is None:
                return "unknown", None
            if r == z3.unsat:
                return ("unknown" if search.narrowed else "unsat"), None
            if r == z3.unknown:
                return "unknown", None
            mod = s.model()
            w, refine = self.enc.concretize(mod, search)
            assert w is not None
            d, rho, xi = w.ranges, w.rho, to_float(mod.eval(p.xi, model_completion=True))
            mem = tuple(to_float(mod.eval(x, model_completion=True)) for x in self.model.memory)
            pairs = [(x, fp(v)) for x, v in zip((*p.d, p.rho, p.xi, *self.model.memory), (*d, rho, xi, *mem))]
            pins: list[z3.BoolRef] = []
            want = _model_output(self.model, pairs, self.form, pins)
            got = _code_output(self.cp, self.form, d, rho, xi, mem)
            what = _differs(got, want)
            if what and not want.error:
                return "sat", Distinguishing(self.form, what, tuple(d), rho, xi, got, want, mem)
            # The code may tell apart readings the model does not (a mutated guard: d = 0.0 vs a
            # re-chosen reading of the same D_i): teach z3 the true D_i of its own readings too.
            own = [to_float(mod.eval(x, model_completion=True)) for x in q.d]
            facts = [
                z3.Implies(x == fp(v), _same_double(X, distance(self.params, i, v)))
                for i, (x, X, v) in enumerate(zip(q.d, q.D, own))
            ]
            facts = [f for f in facts if not z3.is_true(mod.eval(f, model_completion=True))]
            if not refine and not pins and not facts:
                return "sat", f"a model that does not replay (ranges_m={list(d)!r}, rho_m={rho!r}, xi_rad={xi!r}): toolkit bug"
            s.add(*refine, *pins, *facts)  # the readings' true D_i, and the form's own trig values there
        return "unknown", None


__all__ = ["FORMS", "CodeTerms", "numpy_terms", "outputs", "scalar_terms", "validate"]
