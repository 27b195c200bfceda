"""The rule language lowered to sympy: the controller's own expressions as exact terms.

One algebra of ``spec.rules.Fold``: Select is a Piecewise, Min a sympy Min, comparisons sympy
relationals, the trigonometric nodes sympy's functions. Inputs are symbols; a Param is whatever
the caller binds it to (an exact value, or an expression such as Eq. 12 for phi_0). A Const is
the exact rational of its double unless the caller names the exact quantity it stands for (the
double nearest pi is pi): the IMPL-* proofs read constants that way and check each reading is a
correct rounding, so what is proved is the implementation's formula, and the sample beside it
checks its float lowering. Invalid(i) is false: the lowering is over the real readings.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from fractions import Fraction
from typing import final

import sympy as sp
from sympy.functions.elementary.piecewise import ExprCondPair

from spec.rules import (
    Abs,
    Add,
    Algebra,
    And,
    Atan2,
    Bearing,
    Branch,
    Cmp,
    Cond,
    Const,
    Cos,
    Dist,
    Div,
    Expr,
    Fold,
    Goal,
    Invalid,
    Leaf,
    Memory,
    Min,
    Mul,
    Named,
    Neg,
    Not,
    Or,
    Param,
    Reading,
    Select,
    Sin,
    Sqrt,
    State,
    Sub,
    Tan,
    backend,
)

#: A tree lowered: given each state's value, the Piecewise the tree chooses among them.
Choice = Callable[[Callable[[State], sp.Expr]], sp.Expr]

_RELATIONS = {"<": sp.Lt, "<=": sp.Le, ">": sp.Gt, ">=": sp.Ge}


def exact_double(x: float) -> sp.Expr:
    """The exact value of a double as a sympy number (+-oo and nan for the non-finite ones)."""
    if math.isnan(x):
        return sp.nan
    if math.isinf(x):
        return sp.oo if x > 0 else -sp.oo
    f = Fraction(x)
    return sp.Rational(f.numerator, f.denominator)


def distance_symbol(i: int) -> sp.Symbol:
    """D_i, the clipped Eq. 5 distance of sensor i (non-negative)."""
    return sp.Symbol(f"D{i}", nonnegative=True)


def reading_symbol(i: int) -> sp.Symbol:
    """d_i, the raw reading of sensor i (a real reading is non-negative)."""
    return sp.Symbol(f"d{i}", nonnegative=True)


RHO = sp.Symbol("rho", nonnegative=True)
XI = sp.Symbol("xi", real=True)


def _call(f: Callable[..., sp.Expr], *args: sp.Expr) -> sp.Expr:
    """``f(*args)``, unevaluated when an argument is piecewise (the identity prover splits the
    cases first and evaluates each, Piecewise-free, on its own)."""
    return f(*args, evaluate=False) if any(a.has(sp.Piecewise) for a in args) else f(*args)


def _piecewise(a: sp.Expr, cond: sp.Basic, b: sp.Expr) -> sp.Expr:
    """``a`` where ``cond`` holds, else ``b``, left unevaluated: sympy's constructor simplifies
    the condition, which is slow and, for atan2 terms, evaluates them at points they are undefined."""
    if cond is sp.true:
        return a
    if cond is sp.false:
        return b
    pair = sp.Basic.__new__(ExprCondPair, a, cond)
    return sp.Basic.__new__(sp.Piecewise, pair, sp.Basic.__new__(ExprCondPair, b, sp.true))


@final
@backend("sympy")
class SympyLowering(Algebra[sp.Expr, sp.Basic, Choice]):
    """Exact sympy terms of rule-language nodes.

    ``params`` binds Param nodes (unbound ones become real symbols of their name); ``constants``
    maps a double to the exact quantity it stands for; ``given`` replaces a Named quantity by a
    term (a stage's input: phi_d, mu, x_k); ``distances`` defines D_i (default: the symbol D_i).
    Every Named quantity met is recorded in ``seen``, so a stage can be read off a whole command.
    """

    def __init__(
        self,
        params: Mapping[str, sp.Expr] | None = None,
        constants: Mapping[float, sp.Expr] | None = None,
        given: Mapping[str, sp.Expr] | None = None,
        distances: Mapping[int, sp.Expr] | None = None,
    ) -> None:
        self.params = dict(params or {})
        self.constants = dict(constants or {})
        self.given = dict(given or {})
        self.distances = dict(distances or {})
        self.seen: dict[str, sp.Expr] = {}

    def dist(self, node: Dist) -> sp.Expr:
        return self.distances.get(node.index, distance_symbol(node.index))

    def goal(self, node: Goal) -> sp.Expr:
        return RHO

    def param(self, node: Param) -> sp.Expr:
        return self.params.get(node.name, sp.Symbol(node.name, real=True))

    def const(self, node: Const) -> sp.Expr:
        value = float(node.value)
        if value in self.constants:
            return self.constants[value]
        return exact_double(value)

    def named(self, node: Named, expr: sp.Expr) -> sp.Expr:
        out = self.given.get(node.name, expr)
        self.seen[node.name] = out
        return out

    def minimum(self, node: Min, args: tuple[sp.Expr, ...]) -> sp.Expr:
        return _call(sp.Min, *args)

    def add(self, node: Add, a: sp.Expr, b: sp.Expr) -> sp.Expr:
        return a + b

    def sub(self, node: Sub, a: sp.Expr, b: sp.Expr) -> sp.Expr:
        return a - b

    def reading(self, node: Reading) -> sp.Expr:
        return reading_symbol(node.index)

    def bearing(self, node: Bearing) -> sp.Expr:
        return XI

    def memory(self, node: Memory) -> sp.Expr:
        return sp.Symbol(node.name, real=True)

    def mul(self, node: Mul, a: sp.Expr, b: sp.Expr) -> sp.Expr:
        return a * b

    def div(self, node: Div, a: sp.Expr, b: sp.Expr) -> sp.Expr:
        return a / b

    def neg(self, node: Neg, a: sp.Expr) -> sp.Expr:
        return -a

    def sqrt(self, node: Sqrt, a: sp.Expr) -> sp.Expr:
        return _call(sp.sqrt, a)

    def abs(self, node: Abs, a: sp.Expr) -> sp.Expr:
        return _call(sp.Abs, a)

    def select(self, node: Select, cond: sp.Basic, a: sp.Expr, b: sp.Expr) -> sp.Expr:
        return _piecewise(a, cond, b)

    def tan(self, node: Tan, a: sp.Expr) -> sp.Expr:
        return _call(sp.tan, a)

    def cos(self, node: Cos, a: sp.Expr) -> sp.Expr:
        return _call(sp.cos, a)

    def sin(self, node: Sin, a: sp.Expr) -> sp.Expr:
        return _call(sp.sin, a)

    def atan2(self, node: Atan2, y: sp.Expr, x: sp.Expr) -> sp.Expr:
        return _call(sp.atan2, y, x)

    def cmp(self, node: Cmp, a: sp.Expr, b: sp.Expr) -> sp.Basic:
        return _RELATIONS[node.op](a, b)

    def and_(self, node: And, args: tuple[sp.Basic, ...]) -> sp.Basic:
        return sp.And(*args)

    def or_(self, node: Or, args: tuple[sp.Basic, ...]) -> sp.Basic:
        return sp.Or(*args)

    def not_(self, node: Not, arg: sp.Basic) -> sp.Basic:
        return sp.Not(arg)

    def invalid(self, node: Invalid) -> sp.Basic:
        return sp.false

    def leaf(self, node: Leaf) -> Choice:
        return lambda value: value(node.state)

    def branch(self, node: Branch, cond: sp.Basic, then: Choice, else_: Choice) -> Choice:
        return lambda value: _piecewise(then(value), cond, else_(value))


class Lowered:
    """One lowering context: expressions and conditions folded through one ``SympyLowering``
    (shared subterms lowered once), and the Named quantities met on the way."""

    def __init__(self, lowering: SympyLowering) -> None:
        self._lowering = lowering
        self._fold: Fold[sp.Expr, sp.Basic, Choice] = Fold(lowering)

    def expr(self, e: Expr) -> sp.Expr:
        """The sympy term of an expression."""
        return self._fold.expr(e)

    def cond(self, c: Cond) -> sp.Basic:
        """The sympy condition of a condition."""
        return self._fold.cond(c)

    def named(self, name: str) -> sp.Expr:
        """The term of the Named quantity ``name`` (met while lowering an expression before)."""
        return self._lowering.seen[name]
