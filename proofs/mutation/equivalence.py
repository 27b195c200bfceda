"""Equivalence by proof: does a mutant decide like the original on every realisable input?

Both pipelines are compiled to z3 doubles at one shared input point (``proofs.smt.doubles``):
raw readings in [0, range_max] or invalid (NaN, +-inf: a sonar that fails), rho in [0, inf],
xi in [-pi, pi]. The question is whether the state, v or omega can differ (a NaN equals a NaN;
0.0 equals -0.0). Where the two pipelines share their Eq. 5 distances, D_i is the sound
abstraction of ``double_point`` (unsat is a proof); a distance the mutant changes is built from
its real operations in both. A model counts only once it replays: its readings run through both
compiled pipelines and decide differently there (tan, cos, sin and atan2 are uninterpreted, so a
model may rely on a value libm does not give). A timeout, or no replaying model within the
rounds, is ``unknown``: such a mutant is never excluded from the score.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import z3

from nav_impl.compile import CompiledPipeline, compile_pipeline
from proofs.fuzz.strategies import random_batch
from proofs.records import Decided, MutationWitness
from proofs.smt.budget import Budget
from proofs.smt.claims import Search
from proofs.smt.doubles import DoubleArithmetic, DoubleEncoding, DoublePoint, fp, to_float
from proofs.smt.term import TreeTerm, expr_term
from spec.params import Params
from spec.pipeline import Pipeline

EQUIVALENT, DIFFERENT, UNKNOWN = "equivalent", "different", "unknown"

#: Models tried (each refined when it does not replay) before the answer is unknown.
MAX_ROUNDS = 30


@dataclass(frozen=True)
class Equivalence:
    """The answer: equivalent, different (with the replayed witness) or unknown (with why)."""

    status: str
    note: str = ""
    witness: MutationWitness | None = None


@lru_cache(maxsize=8)
def _compiled(pipe: Pipeline, params: Params) -> CompiledPipeline:
    """A pipeline compiled once per process (the original is compared with every mutant; compiling
    is most of a sampled comparison's time)."""
    return compile_pipeline(pipe, params)


def _decided(c: CompiledPipeline, ranges: tuple[float, ...], rho: float, xi: float) -> Decided:
    r = c.run(list(ranges), rho, xi)
    return Decided(c.tree.leaf_states[r.leaf].value, float(r.v_mps), float(r.omega_radps))


def _same_value(a: float, b: float) -> bool:
    return (math.isnan(a) and math.isnan(b)) or a == b


def replay(
    original: Pipeline, mutant: Pipeline, params: Params, ranges: tuple[float, ...], rho: float, xi: float
) -> MutationWitness | None:
    """The witness when the two compiled pipelines decide differently on this input, else None."""
    a = _decided(_compiled(original, params), ranges, rho, xi)
    b = _decided(_compiled(mutant, params), ranges, rho, xi)
    if a.state == b.state and _same_value(a.v_mps, b.v_mps) and _same_value(a.omega_radps, b.omega_radps):
        return None
    return MutationWitness(ranges, rho, xi, a, b)


def _differ(x: z3.FPRef, y: z3.FPRef) -> z3.BoolRef:
    return z3.Not(z3.Or(z3.And(z3.fpIsNaN(x), z3.fpIsNaN(y)), z3.fpEQ(x, y)))


#: Inputs sampled before z3 is asked: most mutants differ somewhere a sample finds at once.
SAMPLES = 4096


def _sampled(original: Pipeline, mutant: Pipeline, params: Params, seed: int = 0) -> MutationWitness | None:
    """A sampled input (readings uniform, at thresholds or all far, some invalid; rho near and far; xi in
    [-pi, pi]) on which the batched pipelines differ, confirmed by the scalar ones; else None."""
    rng = np.random.default_rng(seed)
    d = random_batch(params, SAMPLES, seed)
    # A quarter of the rows far from every obstacle (where clips and the speed factor act).
    far = rng.random(SAMPLES) < 0.25
    d[far] = rng.uniform(0.8 * params.threshold_m, params.range_max_m, (int(far.sum()), d.shape[1]))
    d[rng.random(d.shape) < 0.02] = math.nan
    rho = np.where(rng.random(SAMPLES) < 0.2, rng.uniform(0.0, 2.0 * params.goal_tol_m, SAMPLES), rng.uniform(0.0, 10.0, SAMPLES))
    rho[rng.random(SAMPLES) < 0.2] = math.inf
    xi = rng.uniform(-math.pi, math.pi, SAMPLES)
    ca, cb = _compiled(original, params), _compiled(mutant, params)
    a, b = ca.batch(d, rho, xi), cb.batch(d, rho, xi)
    sa, sb = ca.tree.leaf_codes[a.leaf], cb.tree.leaf_codes[b.leaf]

    def same(x: np.ndarray, y: np.ndarray) -> np.ndarray:
        return (x == y) | (np.isnan(x) & np.isnan(y))

    for row in np.flatnonzero(~((sa == sb) & same(a.v_mps, b.v_mps) & same(a.omega_radps, b.omega_radps)))[:8]:
        found = replay(original, mutant, params, tuple(float(x) for x in d[row]), float(rho[row]), float(xi[row]))
        if found is not None:
            return found
    return None


def equivalence(original: Pipeline, mutant: Pipeline, params: Params, budget_s: float) -> Equivalence:
    """Decide whether ``mutant`` and ``original`` (both at ``params``) decide alike on every realisable input."""
    if mutant == original:
        return Equivalence(EQUIVALENT, "the same pipeline: the controller does not read what the slip changed")
    found = _sampled(original, mutant, params)
    if found is not None:
        return Equivalence(DIFFERENT, "a sampled input, replayed on both compiled pipelines", found)
    budget = Budget(budget_s)
    enc = DoubleEncoding(params, "nonfinite", exact=False)
    p = enc.point
    raw = DoubleArithmetic(DoublePoint(p.d, (), p.rho, p.xi, ()), enc.values, "python")
    changed = [i for i, (a, b) in enumerate(zip(original.distances, mutant.distances)) if a != b]

    def term(pipe: Pipeline) -> TreeTerm:
        D = tuple(expr_term(pipe.distances[i], raw) if i in changed else p.D[i] for i in range(len(p.D)))
        return TreeTerm(pipe.tree, DoubleArithmetic(DoublePoint(p.d, D, p.rho, p.xi, ()), enc.values, "python"))

    t0, t1 = term(original), term(mutant)
    states_differ = t0.state_code() != t1.state_code()
    # The state first (the tree alone, cheap); the commands only once the states agree everywhere.
    questions = [("state", states_differ)]
    if original.commands != mutant.commands or changed:
        v0, w0 = t0.chosen(lambda s: original.command(s).v), t0.chosen(lambda s: original.command(s).omega)
        v1, w1 = t1.chosen(lambda s: mutant.command(s).v), t1.chosen(lambda s: mutant.command(s).omega)
        questions.append(("command", z3.And(z3.Not(states_differ), z3.Or(_differ(v0, v1), _differ(w0, w1)))))
    for what, differs in questions:
        got = _ask(original, mutant, params, enc, differs, changed, budget)
        if got.status != EQUIVALENT:
            return got if got.status == DIFFERENT else Equivalence(UNKNOWN, f"{what}: {got.note}")
    return Equivalence(EQUIVALENT, "z3: no realisable input on which state, v or omega differ (doubles)")


def _ask(
    original: Pipeline,
    mutant: Pipeline,
    params: Params,
    enc: DoubleEncoding,
    differs: z3.BoolRef,
    changed: list[int],
    budget: Budget,
) -> Equivalence:
    p = enc.point
    solver = z3.Solver()
    solver.add(*enc.constraints())
    solver.add(z3.fpLEQ(fp(-math.pi), p.xi), z3.fpLEQ(p.xi, fp(math.pi)))
    solver.add(differs)
    search = Search()
    for _ in range(MAX_ROUNDS):
        r = budget.check(solver)
        if r is None:
            return Equivalence(UNKNOWN, budget.why())
        if r == z3.unsat:
            if search.narrowed:
                return Equivalence(UNKNOWN, "no replaying witness in the narrowed search")
            return Equivalence(EQUIVALENT)
        if r == z3.unknown:
            return Equivalence(UNKNOWN, budget.why(solver))
        model = solver.model()
        w, refine = enc.concretize(model, search)
        assert w is not None
        ranges = tuple(to_float(model.eval(p.d[i], model_completion=True)) if i in changed else x for i, x in enumerate(w.ranges))
        xi = to_float(model.eval(p.xi, model_completion=True))
        found = replay(original, mutant, params, ranges, w.rho, xi)
        if found is not None:
            return Equivalence(DIFFERENT, "a z3 model, replayed on both compiled pipelines", found)
        # The model leaned on an abstraction (a D_i no reading gives, a libm value): exclude this
        # input and learn what the readings really give.
        same_input = z3.And(*(x == fp(v) for x, v in zip(p.d, ranges)), p.rho == fp(w.rho), p.xi == fp(xi))
        solver.add(z3.Not(same_input), *refine)
    return Equivalence(UNKNOWN, f"no replaying witness after {MAX_ROUNDS} models")


__all__ = ["DIFFERENT", "EQUIVALENT", "UNKNOWN", "Equivalence", "equivalence", "replay"]
