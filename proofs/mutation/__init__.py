"""Mutation analysis: small, plausible design slips made by walking the rule tree.

A proof that no mutant can break says little; the tests use these mutants to show that every
proved property is not vacuous (some one-slip mutant of the tree is refuted with a witness).
Each mutant is an ordinary rule tree, so it is compiled, proved and replayed like a variant.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from typing import final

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
    Fold,
    Goal,
    Invalid,
    Leaf,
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
    leaves,
)

OPERATORS = ("leaf-state", "remove-state", "cmp-op", "swap-branches", "bypass-branch", "drop-term", "swap-param")

#: Thresholds a slip may confuse with one another.
_PARAMS = ("robot_radius_m", "security_distance_m", "op1_m", "op2_m", "dbar_m", "goal_tol_m")


@dataclass(frozen=True)
class Mutant:
    """One mutated tree and where and how it differs from the original."""

    operator: str
    path: str
    description: str
    tree: Tree


#: A condition's one-slip variants: (operator, description, mutated condition).
_CondSlips = tuple[tuple[str, str, Cond], ...]
#: A tree's one-slip variants: (path relative to the tree, operator, description, mutated tree).
_TreeSlips = tuple[tuple[str, str, str, Tree], ...]


@final
@backend("mutation")
class _Slips(Algebra[str | None, _CondSlips, _TreeSlips]):
    """Every single slip inside each node, built bottom-up: an expression says which parameter it
    is (if it is one) so that a comparison can confuse it with another threshold."""

    def dist(self, node: Dist) -> str | None:
        return None

    def goal(self, node: Goal) -> str | None:
        return None

    def param(self, node: Param) -> str | None:
        return node.name

    def const(self, node: Const) -> str | None:
        return None

    def named(self, node: Named, expr: str | None) -> str | None:
        return None

    def minimum(self, node: Min, args: tuple[str | None, ...]) -> str | None:
        return None

    def add(self, node: Add, a: str | None, b: str | None) -> str | None:
        return None

    def sub(self, node: Sub, a: str | None, b: str | None) -> str | None:
        return None

    def reading(self, node: Reading) -> str | None:
        return None

    def bearing(self, node: Bearing) -> str | None:
        return None

    def mul(self, node: Mul, a: str | None, b: str | None) -> str | None:
        return None

    def div(self, node: Div, a: str | None, b: str | None) -> str | None:
        return None

    def neg(self, node: Neg, a: str | None) -> str | None:
        return None

    def sqrt(self, node: Sqrt, a: str | None) -> str | None:
        return None

    def abs(self, node: Abs, a: str | None) -> str | None:
        return None

    def select(self, node: Select, cond: _CondSlips, a: str | None, b: str | None) -> str | None:
        return None  # slips are made in the tree's branch conditions, not inside expressions

    def tan(self, node: Tan, a: str | None) -> str | None:
        return None

    def cos(self, node: Cos, a: str | None) -> str | None:
        return None

    def sin(self, node: Sin, a: str | None) -> str | None:
        return None

    def atan2(self, node: Atan2, y: str | None, x: str | None) -> str | None:
        return None

    def cmp(self, node: Cmp, a: str | None, b: str | None) -> _CondSlips:
        text = cond_text(node)
        out = [
            ("cmp-op", f"{text} -> {node.op} becomes {other}", Cmp(other, node.a, node.b))
            for other in CMP_OPS
            if other != node.op
        ]
        for side, name in (("a", a), ("b", b)):
            for other in _PARAMS if name is not None else ():
                if other != name:
                    new = Cmp(node.op, Param(other), node.b) if side == "a" else Cmp(node.op, node.a, Param(other))
                    out.append(("swap-param", f"{text} -> {cond_text(new)}", new))
        return tuple(out)

    @staticmethod
    def _junction(node: And | Or, args: tuple[_CondSlips, ...], build: type[And] | type[Or]) -> _CondSlips:
        out: list[tuple[str, str, Cond]] = []
        for i, arg in enumerate(node.args):
            rest = node.args[:i] + node.args[i + 1 :]
            dropped = rest[0] if len(rest) == 1 else build(rest)
            out.append(("drop-term", f"drop ({cond_text(arg)}) from {cond_text(node)}", dropped))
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
        return (
            ("", "swap-branches", f"if ({text}): then and else swapped", Branch(node.cond, node.else_, node.then)),
            ("", "bypass-branch", f"if ({text}) removed, then kept", node.then),
            ("", "bypass-branch", f"if ({text}) removed, else kept", node.else_),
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


def mutants(tree: Tree) -> Iterator[Mutant]:
    """Every single-slip mutant of ``tree``, in a fixed order (tree order, then operator)."""
    for path, op, description, mutated in Fold(_Slips()).tree(tree):
        yield Mutant(op, path, description, mutated)
    states = sorted({leaf.state for _, leaf in leaves(tree)}, key=lambda s: s.code)
    for s in states:
        for other in State:
            if other is not s:
                yield Mutant("remove-state", "", f"every {s.value} leaf -> {other.value}", Fold(_Relabel(s, other)).tree(tree))


def find(tree: Tree, operator: str, path: str, description: str = "") -> Mutant:
    """The mutant of ``tree`` made by ``operator`` at ``path`` whose description contains ``description``."""
    for m in mutants(tree):
        if m.operator == operator and m.path == path and description in m.description:
            return m
    raise LookupError(f"mutant={operator!r} at path={path!r} with {description!r}: none")
