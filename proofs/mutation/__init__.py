"""Mutation analysis: small, plausible design slips made by one walker over the rule language.

The walker (``_Slips``, one Algebra) gives every slip inside a tree, a condition or an expression;
``mutants`` takes the tree's, ``proofs.mutation.mutant`` those of the whole pipeline below it.
A proof that no mutant can break says little: the tests use these mutants to show that every
proved property is not vacuous, and ``navproof mutate`` scores the evidence on them. Each mutant
is an ordinary rule tree (or pipeline), so it is compiled, proved and replayed like a variant.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import dataclass
from typing import final

from spec.derived import param_values
from spec.params import Params
from spec.rules import (
    CMP_OPS,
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
    Rebuild,
    Select,
    Sin,
    Sqrt,
    State,
    Sub,
    Tan,
    Tree,
    backend,
    cond_text,
    expr_text,
    leaves,
)

#: The operators of a tree's mutants (below the tree, expressions also get shift-const, sign,
#: drop-call, swap-call and swap-quantity).
OPERATORS = (
    "leaf-state",
    "remove-state",
    "cmp-op",
    "swap-branches",
    "bypass-branch",
    "drop-term",
    "swap-param",
    "shift-param",
    "negate-term",
    "reorder-siblings",
    "region-set",
    "swap-operator",
    "swap-operands",
    "drop-arg",
)

#: Thresholds a slip may confuse with one another.
_PARAMS = ("robot_radius_m", "security_distance_m", "op1_m", "op2_m", "dbar_m", "goal_tol_m")

#: The relative nudge of a threshold shift: small enough to be a plausible mis-set constant.
SHIFT = 0.05

#: The region quantities a slip may confuse (Eq. 9's minima, named in every tree).
_REGIONS = ("DL", "DC", "DR", "Dmin")


@dataclass(frozen=True)
class Mutant:
    """One mutated tree and where and how it differs from the original."""

    operator: str
    path: str
    description: str
    tree: Tree


#: An expression's one-slip variants: (operator, description, mutated expression).
_ExprSlips = tuple[tuple[str, str, Expr], ...]
#: A condition's one-slip variants: (operator, description, mutated condition).
_CondSlips = tuple[tuple[str, str, Cond], ...]
#: A tree's one-slip variants: (path relative to the tree, operator, description, mutated tree).
_TreeSlips = tuple[tuple[str, str, str, Tree], ...]


def _nudged(value: float) -> tuple[tuple[str, float], ...]:
    """``value`` nudged up and down by SHIFT (none for 0 or a non-finite value: no nudge is small)."""
    if value == 0.0 or not math.isfinite(value):
        return ()
    return ((f"+{SHIFT:.0%}", value * (1.0 + SHIFT)), (f"-{SHIFT:.0%}", value * (1.0 - SHIFT)))


@final
@backend("mutation")
class _Slips(Algebra[_ExprSlips, _CondSlips, _TreeSlips]):
    """Every single slip inside each node, built bottom-up.

    An expression's slips are local (they change that occurrence only), except inside a Named
    quantity: one quantity (D^L, mu of a state, ...) is one definition, so its slips are global
    and collected in ``quantities``, to be applied wherever the name occurs. ``values`` gives the
    parameters' values (a threshold shift replaces a parameter by its nudged value);
    ``regions`` lets a quantity be confused with another region's minimum (below the tree).
    """

    def __init__(self, values: dict[str, float], n_sensors: int, regions: dict[str, Named] | None = None) -> None:
        self.values = values
        self.n_sensors = n_sensors
        self.regions = regions or {}
        self.quantities: dict[str, list[tuple[str, str, Named]]] = {}

    def dist(self, node: Dist) -> _ExprSlips:
        return ()

    def goal(self, node: Goal) -> _ExprSlips:
        return ()

    def param(self, node: Param) -> _ExprSlips:
        sym = expr_text(node)
        return tuple(("shift-param", f"{sym} {tag}", Const(v)) for tag, v in _nudged(self.values[node.name]))

    def const(self, node: Const) -> _ExprSlips:
        return tuple(("shift-const", f"{node.value!r} {tag}", Const(v)) for tag, v in _nudged(node.value))

    def named(self, node: Named, expr: _ExprSlips) -> _ExprSlips:
        if node.name not in self.quantities:
            self.quantities[node.name] = [(op, f"{node.name}: {desc}", Named(node.name, e)) for op, desc, e in expr]
        if node.name not in self.regions:
            return ()
        return tuple(("swap-quantity", f"{node.name} -> {other}", q) for other, q in self.regions.items() if other != node.name)

    def minimum(self, node: Min, args: tuple[_ExprSlips, ...]) -> _ExprSlips:
        out: list[tuple[str, str, Expr]] = []
        text = expr_text(node)
        indices = [a.index for a in node.args if isinstance(a, Dist)]
        for i, a in enumerate(node.args):
            rest = node.args[:i] + node.args[i + 1 :]
            if rest:
                op = "region-set" if isinstance(a, Dist) else "drop-arg"
                out.append((op, f"{text} without {expr_text(a)}", Min(rest)))
            out += [(op, desc, Min(node.args[:i] + (e,) + node.args[i + 1 :])) for op, desc, e in args[i]]
        if len(indices) == len(node.args):  # a minimum over sensors: add a neighbouring sensor
            for j in sorted({min(indices) - 1, max(indices) + 1}):
                if 0 <= j < self.n_sensors and j not in indices:
                    out.append(("region-set", f"{text} with D{j}", Min((*node.args, Dist(j)))))
        return tuple(out)

    def _binary(self, node: Add | Sub | Mul | Div, a: _ExprSlips, b: _ExprSlips) -> _ExprSlips:
        build = type(node)
        text = expr_text(node)
        swaps: dict[type, type] = {Add: Sub, Sub: Add, Mul: Div, Div: Mul}
        other = swaps[build]
        out: list[tuple[str, str, Expr]] = [
            ("swap-operator", f"{text} -> {expr_text(other(node.a, node.b))}", other(node.a, node.b))
        ]
        if build in (Sub, Div):
            out.append(("swap-operands", f"{text} -> {expr_text(build(node.b, node.a))}", build(node.b, node.a)))
        out += [(op, desc, build(e, node.b)) for op, desc, e in a]
        out += [(op, desc, build(node.a, e)) for op, desc, e in b]
        return tuple(out)

    def add(self, node: Add, a: _ExprSlips, b: _ExprSlips) -> _ExprSlips:
        return self._binary(node, a, b)

    def sub(self, node: Sub, a: _ExprSlips, b: _ExprSlips) -> _ExprSlips:
        return self._binary(node, a, b)

    def reading(self, node: Reading) -> _ExprSlips:
        return ()

    def memory(self, node: Memory) -> _ExprSlips:
        return ()

    def bearing(self, node: Bearing) -> _ExprSlips:
        return (("sign", "xi -> -xi", Neg(node)),)

    def mul(self, node: Mul, a: _ExprSlips, b: _ExprSlips) -> _ExprSlips:
        return self._binary(node, a, b)

    def div(self, node: Div, a: _ExprSlips, b: _ExprSlips) -> _ExprSlips:
        return self._binary(node, a, b)

    def neg(self, node: Neg, a: _ExprSlips) -> _ExprSlips:
        return (("sign", f"{expr_text(node)} -> {expr_text(node.a)}", node.a), *((op, d, Neg(e)) for op, d, e in a))

    def sqrt(self, node: Sqrt, a: _ExprSlips) -> _ExprSlips:
        return (("drop-call", f"{expr_text(node)} -> {expr_text(node.a)}", node.a), *((op, d, Sqrt(e)) for op, d, e in a))

    def abs(self, node: Abs, a: _ExprSlips) -> _ExprSlips:
        return (("drop-call", f"{expr_text(node)} -> {expr_text(node.a)}", node.a), *((op, d, Abs(e)) for op, d, e in a))

    def select(self, node: Select, cond: _CondSlips, a: _ExprSlips, b: _ExprSlips) -> _ExprSlips:
        text = cond_text(node.cond)
        return (
            ("swap-branches", f"({text} ? a : b) -> ({text} ? b : a)", Select(node.cond, node.b, node.a)),
            ("bypass-branch", f"({text} ? a : b) -> a", node.a),
            ("bypass-branch", f"({text} ? a : b) -> b", node.b),
            *((op, d, Select(c, node.a, node.b)) for op, d, c in cond),
            *((op, d, Select(node.cond, e, node.b)) for op, d, e in a),
            *((op, d, Select(node.cond, node.a, e)) for op, d, e in b),
        )

    def tan(self, node: Tan, a: _ExprSlips) -> _ExprSlips:
        return tuple((op, d, Tan(e)) for op, d, e in a)

    def cos(self, node: Cos, a: _ExprSlips) -> _ExprSlips:
        return (("swap-call", f"{expr_text(node)} -> sin", Sin(node.a)), *((op, d, Cos(e)) for op, d, e in a))

    def sin(self, node: Sin, a: _ExprSlips) -> _ExprSlips:
        return (("swap-call", f"{expr_text(node)} -> cos", Cos(node.a)), *((op, d, Sin(e)) for op, d, e in a))

    def atan2(self, node: Atan2, y: _ExprSlips, x: _ExprSlips) -> _ExprSlips:
        return (
            ("swap-operands", f"{expr_text(node)} -> {expr_text(Atan2(node.x, node.y))}", Atan2(node.x, node.y)),
            *((op, d, Atan2(e, node.x)) for op, d, e in y),
            *((op, d, Atan2(node.y, e)) for op, d, e in x),
        )

    def cmp(self, node: Cmp, a: _ExprSlips, b: _ExprSlips) -> _CondSlips:
        text = cond_text(node)
        out: list[tuple[str, str, Cond]] = [
            ("cmp-op", f"{text} -> {node.op} becomes {other}", Cmp(other, node.a, node.b))
            for other in CMP_OPS
            if other != node.op
        ]
        for side, e in (("a", node.a), ("b", node.b)):
            if not isinstance(e, Param):
                continue
            for other in _PARAMS:
                if other != e.name:
                    new = Cmp(node.op, Param(other), node.b) if side == "a" else Cmp(node.op, node.a, Param(other))
                    out.append(("swap-param", f"{text} -> {cond_text(new)}", new))
        out += [(op, f"{text}: {desc}", Cmp(node.op, e, node.b)) for op, desc, e in a]
        out += [(op, f"{text}: {desc}", Cmp(node.op, node.a, e)) for op, desc, e in b]
        return tuple(out)

    @staticmethod
    def _junction(node: And | Or, args: tuple[_CondSlips, ...], build: type[And] | type[Or]) -> _CondSlips:
        out: list[tuple[str, str, Cond]] = []
        for i, arg in enumerate(node.args):
            rest = node.args[:i] + node.args[i + 1 :]
            dropped = rest[0] if len(rest) == 1 else build(rest)
            out.append(("drop-term", f"drop ({cond_text(arg)}) from {cond_text(node)}", dropped))
            if not isinstance(arg, Invalid):  # !invalid(d_i) in the guard is no plausible slip
                negated = arg.arg if isinstance(arg, Not) else Not(arg)
                out.append(
                    (
                        "negate-term",
                        f"negate ({cond_text(arg)}) in {cond_text(node)}",
                        build(node.args[:i] + (negated,) + node.args[i + 1 :]),
                    )
                )
            out += [(op, text, build(node.args[:i] + (sub,) + node.args[i + 1 :])) for op, text, sub in args[i]]
        return tuple(out)

    def and_(self, node: And, args: tuple[_CondSlips, ...]) -> _CondSlips:
        return self._junction(node, args, And)

    def or_(self, node: Or, args: tuple[_CondSlips, ...]) -> _CondSlips:
        return self._junction(node, args, Or)

    def not_(self, node: Not, arg: _CondSlips) -> _CondSlips:
        return tuple((op, text, Not(sub)) for op, text, sub in arg)

    def invalid(self, node: Invalid) -> _CondSlips:
        return ()

    def leaf(self, node: Leaf) -> _TreeSlips:
        return tuple(("", "leaf-state", f"{node.state.value} -> {s.value}", Leaf(s)) for s in State if s is not node.state)

    def branch(self, node: Branch, cond: _CondSlips, then: _TreeSlips, else_: _TreeSlips) -> _TreeSlips:
        text = cond_text(node.cond)
        reorder: _TreeSlips = ()
        if isinstance(node.else_, Branch):  # if a .. else if b ..: test b first
            inner = node.else_
            swapped = Branch(inner.cond, inner.then, Branch(node.cond, node.then, inner.else_))
            reorder = (
                (
                    "",
                    "reorder-siblings",
                    f"if ({text}) and the else-if ({cond_text(inner.cond)}) tested in the other order",
                    swapped,
                ),
            )
        return (
            ("", "swap-branches", f"if ({text}): then and else swapped", Branch(node.cond, node.else_, node.then)),
            ("", "bypass-branch", f"if ({text}) removed, then kept", node.then),
            ("", "bypass-branch", f"if ({text}) removed, else kept", node.else_),
            *reorder,
            *(("", op, desc, Branch(c, node.then, node.else_)) for op, desc, c in cond),
            *(("T" + p, op, desc, Branch(node.cond, t, node.else_)) for p, op, desc, t in then),
            *(("E" + p, op, desc, Branch(node.cond, node.then, t)) for p, op, desc, t in else_),
        )


@final
class _Relabel(Rebuild):
    """The tree with every leaf of one state turned into another."""

    def __init__(self, old: State, new: State) -> None:
        self.old = old
        self.new = new

    def leaf(self, node: Leaf) -> Tree:
        return Leaf(self.new) if node.state is self.old else node


@final
class _Redefine(Rebuild):
    """The tree (or expression) with every occurrence of one named quantity redefined."""

    def __init__(self, new: Named) -> None:
        self.new = new

    def named(self, node: Named, expr: Expr) -> Expr:
        return self.new if node.name == self.new.name else Named(node.name, expr)


def redefine(new: Named) -> Fold[Expr, Cond, Tree]:
    """A fold that replaces every quantity named ``new.name`` by ``new``."""
    return Fold(_Redefine(new))


def mutants(tree: Tree, params: Params) -> Iterator[Mutant]:
    """Every single-slip mutant of ``tree`` at ``params``, in a fixed order: slips at each node (tree
    order, then operator), then each named quantity's redefinitions, then whole-state removals."""
    slips = _Slips(param_values(params), len(params.sensors))
    for path, op, description, mutated in Fold(slips).tree(tree):
        yield Mutant(op, path, description, mutated)
    for variants in slips.quantities.values():
        for op, description, new in variants:
            yield Mutant(op, "", description, redefine(new).tree(tree))
    states = sorted({leaf.state for _, leaf in leaves(tree)}, key=lambda s: s.code)
    for s in states:
        for other in State:
            if other is not s:
                yield Mutant("remove-state", "", f"every {s.value} leaf -> {other.value}", Fold(_Relabel(s, other)).tree(tree))


def find(tree: Tree, params: Params, operator: str, path: str, description: str = "") -> Mutant:
    """The mutant of ``tree`` made by ``operator`` at ``path`` whose description contains ``description``."""
    for m in mutants(tree, params):
        if m.operator == operator and m.path == path and description in m.description:
            return m
    raise LookupError(f"mutant={operator!r} at path={path!r} with {description!r}: none")
