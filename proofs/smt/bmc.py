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
from functools import partial

import z3

from proofs.results import Verdict
from proofs.smt.budget import Budget
from proofs.smt.reals import RealArithmetic, RealParams, RealPoint, fixed_params, rational, real_point
from proofs.smt.term import TreeTerm
from spec.derived import zone_m
from spec.params import Params
from spec.pipeline import Pipeline
from spec.rules import Expr, State
from spec.treefile import MemorySlot

#: Ticks unrolled by default: long enough for a latch to flip twice and come back.
DEFAULT_TICKS = 6
#: The checks, in report order.
CHECKS = ("no-forward-backward-pingpong", "no-turn-pingpong", "pause-releases", "memory-in-domain")
_PAIRS = {
    "no-forward-backward-pingpong": (State.Forward, State.Backward),
    "no-turn-pingpong": (State.TurnLeft, State.TurnRight),
}


@dataclass(frozen=True)
class BmcResult:
    """One bounded check: its name, verdict, the ticks unrolled, time spent, and a refutation's
    trace (memory and state of each tick) or why it is unknown."""

    check: str
    verdict: Verdict
    ticks: int
    elapsed_s: float
    detail: str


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
    memory: tuple[tuple[z3.ArithRef, ...], ...]  # memory[t] is what tick t reads (t = 0..k)
    states: tuple[z3.ArithRef, ...]  # State.code decided at tick t (t = 0..k-1)
    constraints: tuple[z3.BoolRef, ...]


def _in_domain(x: z3.ArithRef, values: Sequence[float]) -> z3.BoolRef:
    return z3.Or([x == rational(v) for v in values])


def _next(slot: MemorySlot, state: State) -> Expr:
    return slot.next[state.code]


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
    memory, states = [mem0], []
    for _ in range(ticks):
        term = TreeTerm(pipe.tree, _TickArithmetic(point, env, params, memory[-1]))
        states.append(term.state_code())
        memory.append(tuple(term.chosen(partial(_next, s)) for s in pipe.memory))
    cons += list(env.constraints)
    return _Unrolled(point, tuple(memory), tuple(states), tuple(cons))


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
    s = z3.Solver()
    s.add(*u.constraints, _claim(name, u, pipe, params))
    budget = Budget(budget_s)
    answer = budget.check(s)
    elapsed = time.perf_counter() - t0
    if answer == z3.unsat:
        return BmcResult(name, Verdict.proved, ticks, elapsed, f"unsat over {ticks} ticks from every memory value")
    if answer is None or answer == z3.unknown:
        return BmcResult(name, Verdict.unknown, ticks, elapsed, budget.why(None if answer is None else s))
    m = s.model()
    codes = [m.eval(x, model_completion=True).as_long() for x in u.states]
    trace = " -> ".join(State.from_code(c).value for c in codes)
    mem = [[str(m.eval(x, model_completion=True)) for x in row] for row in u.memory]
    return BmcResult(name, Verdict.refuted, ticks, elapsed, f"states {trace}; memory {mem}")


def check_all(pipe: Pipeline, params: Params, ticks: int = DEFAULT_TICKS, budget_s: float = 30.0) -> tuple[BmcResult, ...]:
    """Every bounded check of ``pipe``, in ``CHECKS`` order."""
    return tuple(check(pipe, params, name, ticks, budget_s) for name in CHECKS)


__all__ = ["CHECKS", "DEFAULT_TICKS", "BmcResult", "check", "check_all", "unroll"]
