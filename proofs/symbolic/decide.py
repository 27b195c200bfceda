"""How a symbolic claim is decided: sympy proves it, an exact witness refutes it, or neither.

``proved`` comes only from sympy (a difference simplifying to 0, an empty solution set of the
violated inequality); ``refuted`` only from a point where the claim is evaluated to 40 digits and
fails by far more than the working precision; everything else is ``unknown``. Checks run under
a CPU-time budget: they call ``Deadline.check`` between steps and report ``unknown`` when it runs
out. CPU time, not wall time, so a loaded machine that shares the CPU does not cut a check short.
"""

from __future__ import annotations

import functools
import math
import random
import time
from collections.abc import Callable, Iterable, Mapping, Sequence
from typing import Any

import sympy as sp

from proofs.obligation import Outcome
from proofs.records import Erratum, Point, Sampling, SymbolicDetails
from proofs.records import Step as StepRecord
from proofs.results import Verdict

#: Digits for exact evaluation of witnesses, and the size below which a value counts as zero.
DIGITS = 40
ZERO_TOL = sp.Float("1e-25", DIGITS)


class BudgetExceeded(Exception):
    """A check ran out of its time budget (becomes an ``unknown`` verdict, never a pass)."""


class Deadline:
    """CPU-time budget of one check (this process's CPU seconds, z3's included)."""

    def __init__(self, budget_s: float) -> None:
        self.budget_s = budget_s
        self._start = time.process_time()

    @property
    def elapsed_s(self) -> float:
        """CPU seconds since the check started."""
        return time.process_time() - self._start

    def check(self) -> None:
        """Raise BudgetExceeded once the budget is spent."""
        if self.elapsed_s > self.budget_s:
            raise BudgetExceeded(f"after {self.elapsed_s:.2f} s of CPU")


def budgeted(fn: Callable[..., Outcome]) -> Callable[..., Outcome]:
    """Turn ``fn(deadline, ...)`` into ``check(budget_s, ...)`` that reports overruns as unknown."""

    @functools.wraps(fn)
    def run(budget_s: float, *args: Any, **kwargs: Any) -> Outcome:
        deadline = Deadline(budget_s)
        try:
            return fn(deadline, *args, **kwargs)
        except BudgetExceeded as exc:
            return Outcome(Verdict.unknown, message=f"time budget {budget_s:g} s exhausted {exc}")

    return run


def exact(x: float | int) -> sp.Rational:
    """The exact rational value of a float as written (0.22 -> 11/50), for exact comparisons."""
    return sp.Rational(repr(float(x))) if not isinstance(x, int) else sp.Integer(x)


def _sqrt_factored(e: sp.Expr) -> sp.Expr:
    # sqrt(x^4 + 2x^2y^2 + y^4) only collapses to x^2 + y^2 once its radicand is factored.
    return e.replace(
        lambda a: isinstance(a, sp.Pow) and a.exp.is_Rational and a.exp.q == 2, lambda a: sp.Pow(sp.factor(a.base), a.exp)
    )


def _pythagoras(e: sp.Expr) -> sp.Expr:
    """Replace sin(a)^n (n >= 2) by (1 - cos(a)^2) sin(a)^(n-2) until no such power is left."""

    def is_sin_power(t: sp.Basic) -> bool:
        return t.is_Pow and isinstance(t.base, sp.sin) and t.exp.is_Integer and t.exp >= 2

    while e.has(sp.sin) and any(is_sin_power(t) for t in sp.preorder_traversal(e)):
        e = sp.expand(e.replace(is_sin_power, lambda t: (1 - sp.cos(t.base.args[0]) ** 2) * t.base ** (t.exp - 2)))
    return e


def is_zero(expr: sp.Expr, deadline: Deadline) -> bool:
    """Whether sympy reduces ``expr`` to exactly 0 (cheap rewrites first, simplify last)."""
    expr = sp.sympify(expr)
    steps: tuple[Callable[[sp.Expr], sp.Expr], ...] = (
        sp.expand,
        lambda e: sp.expand(sp.expand_trig(e)),
        lambda e: _pythagoras(sp.expand(sp.numer(sp.together(sp.expand_trig(e))))),
        sp.trigsimp,
        lambda e: sp.simplify(_sqrt_factored(sp.simplify(e))),
    )
    for step in steps:
        deadline.check()
        if step(expr) == 0:
            return True
    return False


def value(expr: sp.Expr, point: Mapping[sp.Symbol, sp.Expr]) -> sp.Expr:
    """``expr`` at ``point``, evaluated to DIGITS digits (may be nan/zoo where undefined)."""
    return sp.N(sp.sympify(expr).subs(dict(point)), DIGITS)


def is_number(v: sp.Expr) -> bool:
    """Whether an evaluated value is a finite real number."""
    return bool(v.is_real) and v.is_finite is not False and v not in (sp.nan, sp.zoo, sp.oo, -sp.oo)


def nonzero_at(
    expr: sp.Expr, points: Iterable[Mapping[sp.Symbol, sp.Expr]], deadline: Deadline
) -> dict[sp.Symbol, sp.Expr] | None:
    """The first point where ``expr`` is defined and clearly nonzero, else None."""
    for point in points:
        deadline.check()
        v = value(expr, point)
        if is_number(v) and abs(v) > ZERO_TOL:
            return dict(point)
    return None


def sample_points(symbols: Sequence[sp.Symbol], n: int = 40, seed: int = 3) -> list[dict[sp.Symbol, sp.Rational]]:
    """Deterministic rational points that respect each symbol's sign assumptions."""
    rng = random.Random(seed)
    out = []
    for _ in range(n):
        point = {}
        for s in symbols:
            mag = sp.Rational(rng.randint(1, 97), rng.randint(1, 29))
            if s.is_positive:
                point[s] = mag
            elif s.is_negative:
                point[s] = -mag
            elif s.is_nonnegative:
                point[s] = mag if rng.random() > 0.1 else sp.Integer(0)
            else:
                point[s] = mag if rng.random() < 0.5 else -mag
        out.append(point)
    return out


def floats(point: Mapping[Any, Any]) -> dict[str, Any]:
    """A witness with string keys and plain float values (lists kept as lists, tables as tables)."""
    return {str(k): _plain(v) for k, v in point.items()}


def _plain(v: Any) -> Any:
    if isinstance(v, Mapping):
        return floats(v)
    if isinstance(v, (list, tuple)):
        return [_plain(x) for x in v]
    if isinstance(v, (bool, str)) or v is None:
        return v
    if isinstance(v, int):
        return v
    if isinstance(v, sp.Basic):
        n = sp.N(v, 20)
        if not n.is_number or not n.is_real:
            return sp.sstr(v)  # a symbolic value (for all parameters) travels as text
        v = n
    f = float(v)
    return f if math.isfinite(f) else repr(f)


def identity(
    lhs: sp.Expr,
    rhs: sp.Expr,
    deadline: Deadline,
    symbols: Sequence[sp.Symbol] | None = None,
    points: Iterable[Mapping[sp.Symbol, sp.Expr]] | None = None,
) -> tuple[Verdict, dict[sp.Symbol, sp.Expr] | None]:
    """Decide lhs == rhs: proved if the difference simplifies to 0, refuted at a sample point
    where it is clearly nonzero, unknown otherwise."""
    diff = sp.sympify(lhs) - sp.sympify(rhs)
    if is_zero(diff, deadline):
        return Verdict.proved, None
    syms = list(symbols) if symbols is not None else sorted(diff.free_symbols, key=str)
    witness = nonzero_at(diff, points if points is not None else sample_points(syms), deadline)
    return (Verdict.refuted, witness) if witness is not None else (Verdict.unknown, None)


def never(violation: sp.Basic, var: sp.Symbol, domain: sp.Set, deadline: Deadline) -> tuple[Verdict, sp.Expr | None]:
    """Decide "violation never holds for var in domain": proved when sympy solves the violated
    inequality to the empty set, refuted with a point of a nonempty solution set."""
    deadline.check()
    if violation is sp.false:
        return Verdict.proved, None
    parts = violation.args if isinstance(violation, sp.Or) else (violation,)
    sol = sp.Union(*[sp.solveset(p, var, domain) for p in parts if p is not sp.false])
    if sol is sp.S.EmptySet:
        return Verdict.proved, None
    point = _point_in(sol)
    if point is not None and settle(violation.subs(var, point)) == sp.true:
        return Verdict.refuted, point
    return Verdict.unknown, None


def _point_in(s: sp.Set) -> sp.Expr | None:
    if isinstance(s, sp.FiniteSet):
        return next(iter(s), None)
    if isinstance(s, sp.Union):
        for part in s.args:
            p = _point_in(part)
            if p is not None:
                return p
        return None
    if isinstance(s, sp.Interval):
        lo, hi = s.inf, s.sup
        if lo.is_finite and hi.is_finite:
            return (lo + hi) / 2
        if lo.is_finite:
            return lo + 1
        if hi.is_finite:
            return hi - 1
        return sp.Integer(0)
    return None


def limit(e: sp.Expr, var: sp.Symbol, end: sp.Expr, side: str) -> sp.Expr:
    """One-sided limit of an elementary function (no sign, Abs or Piecewise): by substitution at
    ``end``, or of end + 1/t at t = +-oo, when that gives a plain finite number (continuous
    functions extended to +-oo, atan(oo) = pi/2, give their limits so; an indeterminate form
    gives nan and falls back to sympy's limit)."""
    e, end = sp.sympify(e), sp.sympify(end)
    if not e.has(sp.sign, sp.Abs, sp.Piecewise):
        t = sp.Symbol("t", positive=True)
        tries = [e.subs(var, end)]
        if end.is_finite:
            tries.append(e.subs(var, end + (1 if side == "+" else -1) / t).subs(t, sp.oo))
        for at in tries:
            if at.is_finite and at.is_real and not at.has(sp.AccumBounds, sp.zoo, sp.nan, sp.oo, -sp.oo):
                return at
    return sp.limit(e, var, end, side)


def combine(verdicts: Iterable[Verdict]) -> Verdict:
    """A conjunction's verdict: refuted if any part is, proved if all are, not_refuted if every
    part is proved or (sampled) not refuted, unknown otherwise."""
    vs = list(verdicts)
    if any(v is Verdict.refuted for v in vs):
        return Verdict.refuted
    if vs and all(v is Verdict.proved for v in vs):
        return Verdict.proved
    if vs and all(v in (Verdict.proved, Verdict.not_refuted) for v in vs):
        return Verdict.not_refuted
    return Verdict.unknown


Step = tuple[str, Verdict, "Mapping[Any, Any] | None"]


def conclude(
    steps: Sequence[Step],
    *,
    message: str = "",
    details: Mapping[str, Any] | None = None,
    erratum: Erratum | None = None,
    witness: Mapping[Any, Any] | None = None,
    sampling: Sampling | None = None,
) -> Outcome:
    """An Outcome from named steps: their conjunction, the first refuting step's witness, and
    typed details listing every step, the erratum (if any), the sampling (for a comparison on
    sampled points) and the quantities in ``details`` (names carry units)."""
    verdict = combine(v for _, v, _ in steps)
    if witness is None and verdict is Verdict.refuted:
        witness = next(w for _, v, w in steps if v is Verdict.refuted)
    listed = tuple(StepRecord(name, v, Point.of(floats(w)) if w else None) for name, v, w in steps)
    out = SymbolicDetails(listed, erratum, sampling, Point.of(floats(details or {})))
    if not message and verdict is Verdict.not_refuted and sampling is not None:
        message = f"no disagreement in {len(steps)} step(s), {sampling.points} or more sampled points each: a sample, not a proof"
    if not message:
        failing = [name for name, v, _ in steps if v is not Verdict.proved]
        message = f"all {len(steps)} steps proved" if not failing else "not proved: " + "; ".join(failing)
    return Outcome(verdict, Point.of(floats(witness)) if witness is not None else None, message, out)


def settle(expr: sp.Basic) -> sp.Basic:
    """Decide every relational in ``expr`` that sympy's assumptions can decide (by the sign of
    rhs - lhs), so that Piecewise branches whose conditions follow from assumptions collapse."""

    def decide(rel: sp.Basic) -> sp.Basic:
        gap = sp.simplify(rel.rhs - rel.lhs)
        sign = {
            sp.LessThan: gap.is_nonnegative,
            sp.StrictLessThan: gap.is_positive,
            sp.GreaterThan: gap.is_nonpositive,
            sp.StrictGreaterThan: gap.is_negative,
            sp.Equality: gap.is_zero,
            sp.Unequality: gap.is_nonzero,
        }.get(type(rel))
        return rel if sign is None else sp.true if sign else sp.false

    rels = (sp.LessThan, sp.StrictLessThan, sp.GreaterThan, sp.StrictGreaterThan, sp.Equality, sp.Unequality)
    return sp.sympify(expr).replace(lambda a: isinstance(a, rels), decide)
