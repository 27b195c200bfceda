"""Rule tree -> z3 terms, over an arithmetic that fixes the semantics (exact reals or doubles).

The z3 backend is one algebra of ``spec.rules.fold``; only the leaves of the expression language
(D_i, rho, parameters, constants), min, +, -, the comparisons and Invalid differ between the
semantics, and those come from the arithmetic. Trees, claims and mutants are all the spec.rules
objects the controller runs.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Protocol, final

import z3

from spec.rules import (
    Add,
    Algebra,
    And,
    Branch,
    Cmp,
    Cond,
    Const,
    Dist,
    Expr,
    Fold,
    Goal,
    Invalid,
    Leaf,
    Min,
    Named,
    Not,
    Or,
    Param,
    State,
    Sub,
    Tree,
    backend,
    leaves,
)


class Arithmetic(Protocol):
    """The semantic primitives of one input point: what D_i, rho, a parameter, min, +, -, a
    comparison and Invalid(i) mean."""

    def dist(self, i: int) -> z3.ExprRef: ...
    def goal(self) -> z3.ExprRef: ...
    def param(self, name: str) -> z3.ExprRef: ...
    def const(self, value: float) -> z3.ExprRef: ...
    def add(self, a: z3.ExprRef, b: z3.ExprRef) -> z3.ExprRef: ...
    def sub(self, a: z3.ExprRef, b: z3.ExprRef) -> z3.ExprRef: ...
    def minimum(self, args: Sequence[z3.ExprRef]) -> z3.ExprRef: ...
    def compare(self, op: str, a: z3.ExprRef, b: z3.ExprRef) -> z3.BoolRef: ...
    def invalid(self, i: int) -> z3.BoolRef: ...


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

    def __init__(self, arith: Arithmetic) -> None:
        self.arith = arith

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

    def __init__(self, tree: Tree, arith: Arithmetic) -> None:
        self.tree = tree
        self.arith = arith
        self._fold = Fold(_Z3(arith))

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
