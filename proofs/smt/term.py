"""Rule tree -> z3 terms, over an arithmetic that fixes the semantics (exact reals or doubles).

The z3 backend is one algebra of ``spec.rules.Fold``; the inputs (d_i, D_i, rho, xi), parameters,
constants, the arithmetic and trigonometric operations, the comparisons and Invalid differ
between the semantics, and those come from the arithmetic; Select is z3's If in both. Trees,
claims and mutants are all the spec.rules objects the controller runs.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Protocol, final

import z3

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
    Tree,
    backend,
    leaves,
)


class Arithmetic(Protocol):
    """The semantic primitives of one input point: what d_i, D_i, rho, xi, a parameter, min,
    + - * /, sqrt, |.|, a comparison and Invalid(i) mean, and ``call`` for the trigonometric
    functions (tan, cos, sin, atan2), which both semantics leave uninterpreted."""

    def dist(self, i: int) -> z3.ExprRef: ...
    def goal(self) -> z3.ExprRef: ...
    def param(self, name: str) -> z3.ExprRef: ...
    def const(self, value: float) -> z3.ExprRef: ...
    def add(self, a: z3.ExprRef, b: z3.ExprRef) -> z3.ExprRef: ...
    def sub(self, a: z3.ExprRef, b: z3.ExprRef) -> z3.ExprRef: ...
    def minimum(self, args: Sequence[z3.ExprRef]) -> z3.ExprRef: ...
    def compare(self, op: str, a: z3.ExprRef, b: z3.ExprRef) -> z3.BoolRef: ...
    def invalid(self, i: int) -> z3.BoolRef: ...
    def reading(self, i: int) -> z3.ExprRef: ...
    def bearing(self) -> z3.ExprRef: ...
    def memory(self, i: int, values: tuple[float, ...]) -> z3.ExprRef: ...
    def mul(self, a: z3.ExprRef, b: z3.ExprRef) -> z3.ExprRef: ...
    def div(self, a: z3.ExprRef, b: z3.ExprRef) -> z3.ExprRef: ...
    def neg(self, a: z3.ExprRef) -> z3.ExprRef: ...
    def sqrt(self, a: z3.ExprRef) -> z3.ExprRef: ...
    def abs(self, a: z3.ExprRef) -> z3.ExprRef: ...
    def call(self, name: str, args: Sequence[z3.ExprRef]) -> z3.ExprRef: ...


#: The value a leaf stands for in a nested if-else, from its path and state.
LeafValue = Callable[[str, State], z3.ExprRef]


@dataclass(frozen=True)
class _TreeTerms:
    """A tree's z3 views: its choice as a nested If over leaf values, and the reach conditions."""

    choose: Callable[[str, LeafValue], z3.ExprRef]
    reach: Callable[[str, tuple[z3.BoolRef, ...], dict[str, z3.BoolRef]], None]


@final
@backend("z3")
class _Z3(Algebra[z3.ExprRef, z3.BoolRef, _TreeTerms]):
    """z3 terms in the semantics of an arithmetic."""

    def __init__(self, arith: Arithmetic, mirrored_memory: bool = False) -> None:
        self.arith = arith
        self.mirrored_memory = mirrored_memory
        self.memory_nodes: dict[int, Memory] = {}  # every Memory node folded, by slot

    def dist(self, node: Dist) -> z3.ExprRef:
        return self.arith.dist(node.index)

    def goal(self, node: Goal) -> z3.ExprRef:
        return self.arith.goal()

    def param(self, node: Param) -> z3.ExprRef:
        return self.arith.param(node.name)

    def const(self, node: Const) -> z3.ExprRef:
        return self.arith.const(float(node.value))

    def named(self, node: Named, expr: z3.ExprRef) -> z3.ExprRef:
        return expr

    def minimum(self, node: Min, args: tuple[z3.ExprRef, ...]) -> z3.ExprRef:
        return self.arith.minimum(list(args))

    def add(self, node: Add, a: z3.ExprRef, b: z3.ExprRef) -> z3.ExprRef:
        return self.arith.add(a, b)

    def sub(self, node: Sub, a: z3.ExprRef, b: z3.ExprRef) -> z3.ExprRef:
        return self.arith.sub(a, b)

    def reading(self, node: Reading) -> z3.ExprRef:
        return self.arith.reading(node.index)

    def bearing(self, node: Bearing) -> z3.ExprRef:
        return self.arith.bearing()

    def memory(self, node: Memory) -> z3.ExprRef:
        self.memory_nodes[node.index] = node
        m = self.arith.memory(node.index, node.values)
        if not self.mirrored_memory or not node.mirror:
            return m
        # The memory as the mirror image of the world sees it: each value's image (values outside
        # the slot's are their own image; a mirror question keeps the memory in its values).
        out = m
        for value, image in zip(node.values, node.mirror):
            out = z3.If(m == self.arith.const(value), self.arith.const(image), out)
        return out

    def mul(self, node: Mul, a: z3.ExprRef, b: z3.ExprRef) -> z3.ExprRef:
        return self.arith.mul(a, b)

    def div(self, node: Div, a: z3.ExprRef, b: z3.ExprRef) -> z3.ExprRef:
        return self.arith.div(a, b)

    def neg(self, node: Neg, a: z3.ExprRef) -> z3.ExprRef:
        return self.arith.neg(a)

    def sqrt(self, node: Sqrt, a: z3.ExprRef) -> z3.ExprRef:
        return self.arith.sqrt(a)

    def abs(self, node: Abs, a: z3.ExprRef) -> z3.ExprRef:
        return self.arith.abs(a)

    def select(self, node: Select, cond: z3.BoolRef, a: z3.ExprRef, b: z3.ExprRef) -> z3.ExprRef:
        return z3.If(cond, a, b)

    def tan(self, node: Tan, a: z3.ExprRef) -> z3.ExprRef:
        return self.arith.call("tan", [a])

    def cos(self, node: Cos, a: z3.ExprRef) -> z3.ExprRef:
        return self.arith.call("cos", [a])

    def sin(self, node: Sin, a: z3.ExprRef) -> z3.ExprRef:
        return self.arith.call("sin", [a])

    def atan2(self, node: Atan2, y: z3.ExprRef, x: z3.ExprRef) -> z3.ExprRef:
        return self.arith.call("atan2", [y, x])

    def cmp(self, node: Cmp, a: z3.ExprRef, b: z3.ExprRef) -> z3.BoolRef:
        return self.arith.compare(node.op, a, b)

    def and_(self, node: And, args: tuple[z3.BoolRef, ...]) -> z3.BoolRef:
        return z3.And(list(args))

    def or_(self, node: Or, args: tuple[z3.BoolRef, ...]) -> z3.BoolRef:
        return z3.Or(list(args))

    def not_(self, node: Not, arg: z3.BoolRef) -> z3.BoolRef:
        return z3.Not(arg)

    def invalid(self, node: Invalid) -> z3.BoolRef:
        return self.arith.invalid(node.index)

    def leaf(self, node: Leaf) -> _TreeTerms:
        def reach(path: str, here: tuple[z3.BoolRef, ...], out: dict[str, z3.BoolRef]) -> None:
            out[path] = z3.And(here) if here else z3.BoolVal(True)

        return _TreeTerms(lambda path, value: value(path, node.state), reach)

    def branch(self, node: Branch, cond: z3.BoolRef, then: _TreeTerms, else_: _TreeTerms) -> _TreeTerms:
        def choose(path: str, value: LeafValue) -> z3.ExprRef:
            return z3.If(cond, then.choose(path + "T", value), else_.choose(path + "E", value))

        def reach(path: str, here: tuple[z3.BoolRef, ...], out: dict[str, z3.BoolRef]) -> None:
            out[path] = z3.And(here) if here else z3.BoolVal(True)
            then.reach(path + "T", (*here, cond), out)
            else_.reach(path + "E", (*here, z3.Not(cond)), out)

        return _TreeTerms(choose, reach)


class TreeTerm:
    """The z3 terms of rule-language expressions, conditions and one tree at one input point."""

    def __init__(self, tree: Tree, arith: Arithmetic, mirrored_memory: bool = False) -> None:
        """``mirrored_memory``: every Memory node reads its slot's mirror image (``Memory.mirror``)
        of what the arithmetic remembers: the term at a mirror image of a point."""
        self.tree = tree
        self.arith = arith
        self._z3 = _Z3(arith, mirrored_memory)
        self._fold = Fold(self._z3)

    def memory_domain(self) -> z3.BoolRef:
        """Every memory slot the terms made so far read holds one of its values."""
        doms = [
            z3.Or([self.arith.memory(i, n.values) == self.arith.const(v) for v in n.values])
            for i, n in sorted(self._z3.memory_nodes.items())
            if n.values
        ]
        return z3.And(doms) if doms else z3.BoolVal(True)

    def expr(self, e: Expr) -> z3.ExprRef:
        """The term of an expression."""
        return self._fold.expr(e)

    def cond(self, c: Cond) -> z3.BoolRef:
        """The term of a condition."""
        return self._fold.cond(c)

    def node_conditions(self) -> dict[str, z3.BoolRef]:
        """For every node path, the condition under which evaluation reaches that node."""
        out: dict[str, z3.BoolRef] = {}
        self._fold.tree(self.tree).reach("", (), out)
        return out

    def leaf_conditions(self) -> list[tuple[str, State, z3.BoolRef]]:
        """(path, state, path condition) for every leaf, in ``spec.rules.leaves`` order."""
        nodes = self.node_conditions()
        return [(p, leaf.state, nodes[p]) for p, leaf in leaves(self.tree)]

    def is_state(self, states: frozenset[State] | State) -> z3.BoolRef:
        """Whether the tree's decision is (one of) ``states``: the choice is the nested if-else."""
        wanted = {states} if isinstance(states, State) else set(states)
        return self._fold.tree(self.tree).choose("", lambda path, state: z3.BoolVal(state in wanted))

    def leaf_index(self) -> z3.ArithRef:
        """The index (``spec.rules.leaves`` order, as the compiled controller returns) of the leaf taken."""
        index = {p: i for i, (p, _) in enumerate(leaves(self.tree))}
        return self._fold.tree(self.tree).choose("", lambda path, state: z3.IntVal(index[path]))

    def state_code(self) -> z3.ArithRef:
        """The ``State.code`` of the decision."""
        return self._fold.tree(self.tree).choose("", lambda path, state: z3.IntVal(state.code))

    def chosen(self, value: Callable[[State], Expr]) -> z3.ExprRef:
        """The term of the expression ``value(state)`` for the state the tree decides."""
        return self._fold.tree(self.tree).choose("", lambda path, state: self.expr(value(state)))


def expr_term(e: Expr, arith: Arithmetic) -> z3.ExprRef:
    """The term of one expression outside any tree (e.g. Eq. 5 of a raw reading)."""
    return Fold(_Z3(arith)).expr(e)
