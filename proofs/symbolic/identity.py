"""Decide that two piecewise sympy terms are equal on a domain: sympy first, then z3 reals.

Both terms are split into cases (a Piecewise-free value under a Piecewise-free condition, the
cases of one term disjoint), wherever their Piecewise sit, conditions included. Each pair of cases
that can hold together on the domain must have equal values: syntactically, by sympy, or by z3
over the reals, which gets the same terms with pi enclosed by rationals and the trigonometric
functions uninterpreted plus a few true facts about them (ranges, signs on open quadrants). An
uninterpreted function stands for every function, so unsat is a proof for the real one; a z3
model is no counterexample (its tan need not be tan), so a pair that does not close is left
open, never refuted: the sampled comparison beside the proof is what refutes.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import sympy as sp
import z3

from proofs.smt.budget import Budget
from proofs.symbolic.decide import Deadline

#: Per-query z3 budget (seconds, in z3 units: proofs.smt.budget): each question is a small quantifier-free formula.
QUERY_S = 2.0
#: More cases than this on one side is no longer a proof worth attempting in a check's budget.
MAX_CASES = 400

Case = tuple[sp.Expr, sp.Basic]


class Unsupported(Exception):
    """A term z3 reals cannot express (infinities, NaN, a non-square-root power)."""


def cases(e: sp.Basic) -> list[Case]:
    """``e`` as disjoint (value, condition) cases, no Piecewise left in either."""
    e = sp.sympify(e)
    if not e.has(sp.Piecewise):
        return [(e, sp.true)]
    if isinstance(e, sp.Piecewise):
        out: list[Case] = []
        prior: list[sp.Basic] = []
        for value, cond in e.args:
            here = sp.And(flat_condition(cond), *[sp.Not(p) for p in prior])
            prior.append(flat_condition(cond))
            if here is sp.false:
                continue
            out += [(v, sp.And(here, c)) for v, c in cases(value) if sp.And(here, c) is not sp.false]
        return out
    out = []
    for combo in itertools.product(*(cases(a) for a in e.args)):
        cond = sp.And(*(c for _, c in combo))
        if cond is not sp.false:
            out.append((_apply(e.func, tuple(v for v, _ in combo)), cond))
    return out


def _apply(func: Any, args: tuple[sp.Basic, ...]) -> sp.Basic:
    """``func(*args)``, where a comparison with a NaN operand is what IEEE 754 makes it (the code's
    semantics): false, and true for ``!=``. sympy refuses to build one."""
    try:
        return func(*args)
    except TypeError:
        if isinstance(func, type) and issubclass(func, sp.core.relational.Relational) and any(a is sp.nan for a in args):
            return sp.true if func is sp.Ne else sp.false
        raise


def flat_condition(c: sp.Basic) -> sp.Basic:
    """A condition with no Piecewise inside (its comparisons split by cases)."""
    c = sp.sympify(c)
    if not c.has(sp.Piecewise):
        return c
    return sp.Or(*(sp.And(v, k) for v, k in cases(c)))


@dataclass
class _Z3:
    """sympy -> z3 reals, with the side facts every translated function application brings."""

    facts: list[z3.BoolRef]
    memo: dict[sp.Basic, z3.ExprRef]
    pi: z3.ArithRef

    @staticmethod
    def new() -> _Z3:
        pi = z3.Real("pi")
        bounds = [pi > z3.RealVal("314159265358979/100000000000000"), pi < z3.RealVal("314159265358980/100000000000000")]
        return _Z3(bounds, {}, pi)

    def fn(self, name: str, args: Sequence[z3.ExprRef]) -> z3.ArithRef:
        return z3.Function(f"sym_{name}", *[z3.RealSort()] * (len(args) + 1))(*args)

    def term(self, e: sp.Basic) -> z3.ExprRef:
        if e in self.memo:
            return self.memo[e]
        out = self._term(e)
        if isinstance(e, sp.Expr) and e.is_number and not e.is_Rational and e.is_real:
            # A constant such as atan(7/4) or pi/2: enclose its value (to 30 digits) by rationals.
            v, tol = sp.Rational(sp.N(e, 40)), sp.Rational(1, 10**30)
            self.facts += [out > z3.RealVal(f"{(v - tol).p}/{(v - tol).q}"), out < z3.RealVal(f"{(v + tol).p}/{(v + tol).q}")]
        self.memo[e] = out
        return out

    def _term(self, e: sp.Basic) -> z3.ExprRef:
        pi = self.pi
        if e is sp.true or e is sp.S.true:
            return z3.BoolVal(True)
        if e is sp.false or e is sp.S.false:
            return z3.BoolVal(False)
        if e.is_Symbol:
            x = z3.Real(str(e))
            if e.is_positive:
                self.facts.append(x > 0)
            elif e.is_nonnegative:
                self.facts.append(x >= 0)
            return x
        if e is sp.pi:
            return pi
        if e.is_Rational:
            return z3.RealVal(f"{e.p}/{e.q}")
        if e.has(sp.oo, -sp.oo, sp.nan, sp.zoo) or e.is_Float:
            raise Unsupported(str(e))
        a = [self.term(x) for x in e.args]
        if isinstance(e, sp.Add):
            return z3.Sum(a)
        if isinstance(e, sp.Mul):
            return z3.Product(a)
        if isinstance(e, sp.Pow):
            base, n = a[0], e.args[1]
            if n.is_Integer:
                k = int(n)
                p = z3.Product([base] * abs(k)) if k else z3.RealVal(1)
                return p if k > 0 else 1 / p
            if n == sp.Rational(1, 2) or n == sp.Rational(-1, 2):
                s = z3.FreshReal("sqrt")
                self.facts += [s >= 0, s * s == base]
                return s if n > 0 else 1 / s
            raise Unsupported(str(e))
        if isinstance(e, sp.Abs):
            return z3.If(a[0] >= 0, a[0], -a[0])
        if isinstance(e, sp.sign):
            return z3.If(a[0] > 0, z3.RealVal(1), z3.If(a[0] < 0, z3.RealVal(-1), z3.RealVal(0)))
        if isinstance(e, (sp.Min, sp.Max)):
            out = a[0]
            for x in a[1:]:
                out = z3.If(x < out, x, out) if isinstance(e, sp.Min) else z3.If(x > out, x, out)
            return out
        if isinstance(e, sp.Piecewise):
            pieces = [(self.term(v), self.term(c)) for v, c in e.args]
            if not z3.is_true(z3.simplify(pieces[-1][1])):
                raise Unsupported("Piecewise without an otherwise branch")
            out = pieces[-1][0]
            for v, c in reversed(pieces[:-1]):
                out = z3.If(c, v, out)
            return out
        if isinstance(e, sp.cot):
            return 1 / self._trig("tan", a[0])
        if isinstance(e, (sp.tan, sp.sin, sp.cos, sp.atan)):
            return self._trig(type(e).__name__, a[0])
        if isinstance(e, sp.atan2):
            t = self.fn("atan2", a)
            self.facts += [t > -pi, t <= pi]
            return t
        relations = {
            sp.StrictLessThan: lambda x, y: x < y,
            sp.LessThan: lambda x, y: x <= y,
            sp.StrictGreaterThan: lambda x, y: x > y,
            sp.GreaterThan: lambda x, y: x >= y,
            sp.Equality: lambda x, y: x == y,
            sp.Unequality: lambda x, y: x != y,
        }
        if type(e) in relations:
            return relations[type(e)](a[0], a[1])
        if isinstance(e, sp.And):
            return z3.And(a)
        if isinstance(e, sp.Or):
            return z3.Or(a)
        if isinstance(e, sp.Not):
            return z3.Not(a[0])
        if isinstance(e, sp.ITE):
            return z3.If(a[0], a[1], a[2])
        raise Unsupported(type(e).__name__)

    def _trig(self, name: str, x: z3.ExprRef) -> z3.ArithRef:
        """An uninterpreted function application with true facts about the real function."""
        t, pi = self.fn(name, [x]), self.pi
        if name in ("sin", "cos"):
            self.facts += [t >= -1, t <= 1]
        if name == "atan":
            self.facts += [t > -pi / 2, t < pi / 2, (t > 0) == (x > 0), (t < 0) == (x < 0)]
        if name == "tan":
            # tan's sign on each open quadrant of (-pi, pi) (it is undefined at +-pi/2).
            self.facts += [
                z3.Implies(z3.And(x > 0, x < pi / 2), t > 0),
                z3.Implies(z3.And(x > -pi / 2, x < 0), t < 0),
                z3.Implies(z3.And(x > pi / 2, x < pi), t < 0),
                z3.Implies(z3.And(x > -pi, x < -pi / 2), t > 0),
            ]
        return t


def _unsat(formula: sp.Basic, deadline: Deadline) -> bool | None:
    """Whether z3 proves ``formula`` unsatisfiable over the reals (None: it cannot be expressed)."""
    deadline.check()
    tr = _Z3.new()
    try:
        f = tr.term(formula)
    except Unsupported:
        return None
    s = z3.Solver()
    s.add(*tr.facts, f)
    return Budget(QUERY_S).check(s) == z3.unsat


def _same(a: sp.Expr, b: sp.Expr, where: sp.Basic, deadline: Deadline) -> bool:
    """a == b wherever ``where`` holds: syntactically, by sympy, or by z3."""
    if a == b:
        return True
    deadline.check()
    if not (a.has(sp.oo, -sp.oo, sp.nan, sp.zoo) or b.has(sp.oo, -sp.oo, sp.nan, sp.zoo)):
        if sp.expand(a - b) == 0:
            return True
        return bool(_unsat(sp.And(where, sp.Ne(a, b)), deadline))
    return False


@dataclass(frozen=True)
class Decision:
    """Whether two terms are proved equal on a domain, the case pairs compared and one left open."""

    proved: bool
    pairs: int
    open_case: str = ""


def equal_on(impl: sp.Basic, spec: sp.Basic, domain: sp.Basic, deadline: Deadline) -> Decision:
    """Decide impl == spec for every point of ``domain`` (a sympy condition over their symbols)."""
    deadline.check()
    if not (impl.has(sp.Piecewise) or spec.has(sp.Piecewise)) and _same(impl, spec, domain, deadline):
        return Decision(True, 1)
    left, right = cases(impl), cases(spec)
    if len(left) > MAX_CASES or len(right) > MAX_CASES:
        return Decision(False, 0, f"{len(left)} x {len(right)} cases: too many to compare")
    pairs = 0
    for (a, ca), (b, cb) in itertools.product(left, right):
        where = sp.And(domain, ca, cb)
        if where is sp.false or _unsat(where, deadline):
            continue
        pairs += 1
        if not _same(a, b, where, deadline):
            return Decision(False, pairs, f"{sp.sstr(a)} vs {sp.sstr(b)} where {sp.sstr(where)}")
    return Decision(True, pairs)
