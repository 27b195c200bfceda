"""Bounded model checking of a stateful controller's memory on static readings (exact reals).

With the readings, rho and xi held fixed, a memoryless tree decides the same state every tick; a
stateful one may not, since its memory changes. Unrolled k ticks from any memory value of the
slots' domains, z3 is asked for: a switch between Forward and Backward or between TurnLeft and
TurnRight on consecutive ticks (the ping-pong of issue 15), a Pause while the security zone is
clear (what a latched Pause would be: memory must never hold the robot once the zone clears), and
a next memory outside the slots' values. Each answer is ``proved`` only on unsat, ``refuted`` with
the model's readings, memory and states, ``unknown`` on a timeout.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction
from functools import partial

import z3

from nav_impl.compile import CompiledPipeline
from proofs.obligation import Obligation, Outcome
from proofs.records import Behaviour, Inputs, SmtDetails, SmtWitness
from proofs.results import Verdict
from proofs.smt.budget import Budget
from proofs.smt.margin import reads_input, thresholds
from proofs.smt.reals import RealArithmetic, RealParams, RealPoint, fixed_params, rational, reading_for, real_point
from proofs.smt.term import TreeTerm
from spec.configs import Config, Selected
from spec.derived import zone_m
from spec.params import Params
from spec.pipeline import Pipeline, pipeline
from spec.rules import Expr, State

#: Ticks unrolled by default: long enough for a latch to flip twice and come back.
DEFAULT_TICKS = 6
#: A refutation's model is first asked to keep every threshold this far (metres) from equality at
#: every tick (or to tie two readings' quantities exactly), within this share of the budget
#: (seconds): a model on a threshold (D_min = R + D_s exactly) may take the other branch once its
#: readings are rounded to doubles, and not replay.
CLEAR_M = 1e-9
CLEAR_S = 5.0
#: The checks, in report order.
CHECKS = ("no-forward-backward-pingpong", "no-turn-pingpong", "pause-releases", "memory-in-domain")
_PAIRS = {
    "no-forward-backward-pingpong": (State.Forward, State.Backward),
    "no-turn-pingpong": (State.TurnLeft, State.TurnRight),
}


#: Each check as an obligation of the catalogue: its id and the sentence it proves.
STATEMENTS = {
    "no-forward-backward-pingpong": (
        "BMC-NO-FORWARD-BACKWARD",
        "On static readings (readings, rho and xi held fixed) the stateful controller never switches between "
        "Forward and Backward on consecutive ticks within {k} ticks, from any memory value.",
    ),
    "no-turn-pingpong": (
        "BMC-NO-TURN-PINGPONG",
        "On static readings the stateful controller never switches between TurnLeft and TurnRight on consecutive "
        "ticks within {k} ticks, from any memory value.",
    ),
    "pause-releases": (
        "BMC-PAUSE-RELEASES",
        "On static readings with the security zone clear (every D_i >= R + D_s) and the goal not reached, the "
        "stateful controller does not pause at any of {k} ticks, from any memory value: memory never holds a Pause.",
    ),
    "memory-in-domain": (
        "BMC-MEMORY-IN-DOMAIN",
        "On static readings the stateful controller's memory stays within its slots' declared values for {k} "
        "ticks, from any of those values.",
    ),
}


@dataclass(frozen=True)
class BmcResult:
    """One bounded check: its name, verdict, the ticks unrolled, time spent, and a refutation's
    trace (memory and state of each tick) or why it is unknown; a refutation's input (raw
    readings, rho, the goal bearing and the first tick's memory)."""

    check: str
    verdict: Verdict
    ticks: int
    elapsed_s: float
    detail: str
    ranges: tuple[float, ...] = ()
    rho: float = 0.0
    xi: float = 0.0
    memory: tuple[float, ...] = ()


class _TickArithmetic(RealArithmetic):
    """The real semantics at one tick: the shared static point, with this tick's memory terms."""

    def __init__(self, point: RealPoint, env: RealParams, params: Params, memory: Sequence[z3.ArithRef]) -> None:
        super().__init__(point, env, params)
        self._memory = tuple(memory)

    def memory(self, i: int, values: tuple[float, ...]) -> z3.ArithRef:
        return self._memory[i]


@dataclass(frozen=True)
class _Unrolled:
    point: RealPoint
    xi: z3.ArithRef
    memory: tuple[tuple[z3.ArithRef, ...], ...]  # memory[t] is what tick t reads (t = 0..k)
    states: tuple[z3.ArithRef, ...]  # State.code decided at tick t (t = 0..k-1)
    constraints: tuple[z3.BoolRef, ...]
    clear: z3.BoolRef  # every threshold of every tick at least CLEAR_M from equality


def _value(v: z3.ExprRef) -> Fraction:
    """A model's real value as a rational (algebraic values to 60 digits)."""
    v = v.approx(60) if z3.is_algebraic_value(v) else v
    return Fraction(v.numerator_as_long(), v.denominator_as_long())


def _in_domain(x: z3.ArithRef, values: Sequence[float]) -> z3.BoolRef:
    return z3.Or([x == rational(v) for v in values])


def _next(pipe: Pipeline, i: int, state: State) -> Expr:
    # What the compiled pipeline remembers after a decision in ``state``: its command's memory.
    return pipe.command(state).memory[i]


def unroll(pipe: Pipeline, params: Params, ticks: int) -> _Unrolled:
    """The tree and its next-memory terms over ``ticks`` ticks of one static reading vector, from
    any memory value in the slots' domains."""
    env = fixed_params(params)
    point = real_point(params, env, "bmc_")
    cons: list[z3.BoolRef] = [*point.constraints, point.rho >= 0]
    xi = z3.Real("bmc_xi")
    cons += [xi >= rational(-math.pi), xi <= rational(math.pi)]
    mem0 = tuple(z3.Real(f"bmc_m0_{s.node.name}") for s in pipe.memory)
    cons += [_in_domain(m, s.values) for m, s in zip(mem0, pipe.memory)]
    memory, states, clear = [mem0], [], []
    eps = rational(CLEAR_M)
    for _ in range(ticks):
        term = TreeTerm(pipe.tree, _TickArithmetic(point, env, params, memory[-1]))
        states.append(term.state_code())
        memory.append(tuple(term.chosen(partial(_next, pipe, i)) for i in range(len(pipe.memory))))
        for c in thresholds(pipe.tree):
            a, b = term.expr(c.a), term.expr(c.b)
            # Two readings' quantities may also tie exactly (D^L = D^R: the mirror sensors read
            # alike, and equal readings round alike), the ties a latch exists for.
            tie = [a == b] if reads_input(c.a) and reads_input(c.b) else []
            clear.append(z3.Or(a - b >= eps, b - a >= eps, *tie))
    cons += list(env.constraints)
    return _Unrolled(point, xi, tuple(memory), tuple(states), tuple(cons), z3.And(clear))


def _claim(check: str, u: _Unrolled, pipe: Pipeline, params: Params) -> z3.BoolRef:
    """The formula whose satisfiability refutes ``check``."""
    if check in _PAIRS:
        a, b = (z3.IntVal(s.code) for s in _PAIRS[check])
        switches = [z3.Or(z3.And(x == a, y == b), z3.And(x == b, y == a)) for x, y in zip(u.states, u.states[1:])]
        return z3.Or(switches) if switches else z3.BoolVal(False)
    if check == "pause-releases":
        zone = rational(zone_m(params))
        clear = z3.And([d >= zone for d in u.point.D] + [u.point.rho > rational(params.goal_tol_m)])
        return z3.And(clear, z3.Or([s == z3.IntVal(State.Pause.code) for s in u.states]))
    assert check == "memory-in-domain", check
    outside = [z3.Not(_in_domain(m, s.values)) for row in u.memory[1:] for m, s in zip(row, pipe.memory)]
    return z3.Or(outside) if outside else z3.BoolVal(False)


def check(pipe: Pipeline, params: Params, name: str, ticks: int = DEFAULT_TICKS, budget_s: float = 30.0) -> BmcResult:
    """One bounded check of ``pipe`` over ``ticks`` ticks: proved on unsat only."""
    t0 = time.perf_counter()
    u = unroll(pipe, params, ticks)
    # In a context of its own, the model z3 picks does not depend on what this process asked z3
    # before (in the shared context a refutation's model, and whether it replays, did).
    ctx = z3.Context()
    s = z3.Solver(ctx=ctx)
    s.add(*(c.translate(ctx) for c in (*u.constraints, _claim(name, u, pipe, params))))
    budget = Budget(budget_s)
    answer = budget.check(s)
    elapsed = time.perf_counter() - t0
    if answer == z3.unsat:
        return BmcResult(name, Verdict.proved, ticks, elapsed, f"unsat over {ticks} ticks from every memory value")
    if answer is None or answer == z3.unknown:
        return BmcResult(name, Verdict.unknown, ticks, elapsed, budget.why(None if answer is None else s))
    m = s.model()
    # A model clear of every threshold replays once rounded to doubles; only a found one is taken.
    wide = z3.Bool("bmc_clear", ctx)
    s.add(z3.Implies(wide, u.clear.translate(ctx)))
    if budget.part(CLEAR_S).check(s, wide) == z3.sat:
        m = s.model()
    elapsed = time.perf_counter() - t0
    ev_z3 = lambda x: m.eval(x.translate(ctx), model_completion=True)  # noqa: E731
    codes = [ev_z3(x).as_long() for x in u.states]
    trace = " -> ".join(State.from_code(c).value for c in codes)
    mem = [[str(ev_z3(x)) for x in row] for row in u.memory]
    ev = lambda x: _value(ev_z3(x))  # noqa: E731
    ranges = tuple(reading_for(params, i, ev(x)) for i, x in enumerate(u.point.U))
    memory0 = tuple(float(ev(x)) for x in u.memory[0])
    detail = f"states {trace}; memory {mem}"
    return BmcResult(name, Verdict.refuted, ticks, elapsed, detail, ranges, float(ev(u.point.rho)), float(ev(u.xi)), memory0)


def check_all(pipe: Pipeline, params: Params, ticks: int = DEFAULT_TICKS, budget_s: float = 30.0) -> tuple[BmcResult, ...]:
    """Every bounded check of ``pipe``, in ``CHECKS`` order."""
    return tuple(check(pipe, params, name, ticks, budget_s) for name in CHECKS)


def replays(cp: CompiledPipeline, r: BmcResult) -> str:
    """The trace the compiled pipeline (scalar form) decides on a refutation's static input from its
    memory, and whether it shows the refuted check ("" when it does not)."""
    memory, states = r.memory, []
    for _ in range(r.ticks):
        run = cp.run(list(r.ranges), r.rho, r.xi, memory)
        states.append(cp.tree.leaf_states[run.leaf])
        memory = run.memory
    if r.check in _PAIRS:
        pair = set(_PAIRS[r.check])
        shown = any({a, b} == pair for a, b in zip(states, states[1:]))
    elif r.check == "pause-releases":
        shown = State.Pause in states  # the model's readings keep the zone clear (the claim)
    else:
        shown = True  # a next memory outside the domain is the model's term, not a trace
    return " -> ".join(s.value for s in states) if shown else ""


def _outcome(cfg: Config, name: str, budget_s: float) -> Outcome:
    from nav_impl.controller import compiled_pipeline

    pipe = pipeline(cfg.variant, cfg.params, cfg.law, cfg.policy)
    r = check(pipe, cfg.params, name, DEFAULT_TICKS, budget_s)
    details = SmtDetails(questions=1, semantics=("real",), claim="consequence", claim_reason=_REASON)
    if r.verdict is not Verdict.refuted:
        return Outcome(r.verdict, message=f"{r.detail} ({r.elapsed_s:.2f} s)", details=details)
    shown = replays(compiled_pipeline(cfg.variant, cfg.params, cfg.law, cfg.policy), r)
    if not shown:
        why = f"a model that does not replay on the compiled pipeline: {r.detail}"
        return Outcome(Verdict.error, message=why, details=details)
    inputs = Inputs(r.ranges, r.rho, memory=r.memory)
    witness = SmtWitness(inputs, Behaviour(state=shown.split(" -> ")[0], leaf="", claim=shown), "real")
    return Outcome(Verdict.refuted, witness, f"{r.detail}; replayed (xi_rad={r.xi!r}): {shown}", details)


#: Why these are consequences, not restatements: no rule states how memory evolves across ticks.
_REASON = "the tree and its next-memory expressions unrolled over ticks; no rule states it"


def obligations(selected: Sequence[Selected]) -> list[Obligation]:
    """One obligation per bounded check and selected stateful configuration (a pipeline with memory)."""
    out = []
    for sel in selected:
        cfg = sel.config
        if not pipeline(cfg.variant, cfg.params, cfg.law, cfg.policy).memory:
            continue
        for name in CHECKS:
            oid, statement = STATEMENTS[name]
            check_ = partial(_outcome, cfg, name)
            out.append(Obligation(oid, "smt", statement.format(k=DEFAULT_TICKS), sel.role, cfg.name, check_, stage="smt"))
    return out


__all__ = ["CHECKS", "DEFAULT_TICKS", "STATEMENTS", "BmcResult", "check", "check_all", "obligations", "replays", "unroll"]
