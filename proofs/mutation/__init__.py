"""Mutation analysis: small, plausible design slips made by walking the rule tree.

A proof that no mutant can break says little; the tests use these mutants to show that every
proved property is not vacuous (some one-slip mutant of the tree is refuted with a witness).
Each mutant is an ordinary rule tree, so it is compiled, proved and replayed like a variant.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

from spec.rules import (
    CMP_OPS,
    And,
    Branch,
    Cmp,
    Cond,
    Leaf,
    Not,
    Or,
    Param,
    State,
    Tree,
    cond_text,
    nodes,
    replace_at,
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


def _cond_variants(c: Cond) -> Iterator[tuple[str, str, Cond]]:
    """(operator, description, mutated condition) for one slip anywhere inside ``c``."""
    match c:
        case Cmp(op, a, b):
            for other in CMP_OPS:
                if other != op:
                    yield "cmp-op", f"{cond_text(c)} -> {op} becomes {other}", Cmp(other, a, b)
            for side, expr in (("a", a), ("b", b)):
                if isinstance(expr, Param):
                    for name in _PARAMS:
                        if name != expr.name:
                            new = Cmp(op, Param(name), b) if side == "a" else Cmp(op, a, Param(name))
                            yield "swap-param", f"{cond_text(c)} -> {cond_text(new)}", new
        case And(args) | Or(args):
            build = And if isinstance(c, And) else Or
            for i, arg in enumerate(args):
                rest = args[:i] + args[i + 1 :]
                dropped = rest[0] if len(rest) == 1 else build(rest)
                yield "drop-term", f"drop ({cond_text(arg)}) from {cond_text(c)}", dropped
                for op, text, sub in _cond_variants(arg):
                    yield op, text, build(args[:i] + (sub,) + args[i + 1 :])
        case Not(arg):
            for op, text, sub in _cond_variants(arg):
                yield op, text, Not(sub)


def mutants(tree: Tree) -> Iterator[Mutant]:
    """Every single-slip mutant of ``tree``, in a fixed order (tree order, then operator)."""
    states = sorted({leaf.state for _, leaf in nodes(tree) if isinstance(leaf, Leaf)}, key=lambda s: s.code)
    for path, node in nodes(tree):
        if isinstance(node, Leaf):
            for s in State:
                if s is not node.state:
                    yield Mutant("leaf-state", path, f"{node.state.value} -> {s.value}", replace_at(tree, path, Leaf(s)))
            continue
        assert isinstance(node, Branch)
        yield Mutant(
            "swap-branches",
            path,
            f"if ({cond_text(node.cond)}): then and else swapped",
            replace_at(tree, path, Branch(node.cond, node.else_, node.then)),
        )
        for keep, sub in (("then", node.then), ("else", node.else_)):
            yield Mutant("bypass-branch", path, f"if ({cond_text(node.cond)}) removed, {keep} kept", replace_at(tree, path, sub))
        for op, text, cond in _cond_variants(node.cond):
            yield Mutant(op, path, text, replace_at(tree, path, Branch(cond, node.then, node.else_)))
    for s in states:
        for other in State:
            if other is not s:
                yield Mutant("remove-state", "", f"every {s.value} leaf -> {other.value}", _relabel(tree, s, other))


def _relabel(tree: Tree, old: State, new: State) -> Tree:
    """``tree`` with every leaf of state ``old`` turned into ``new``."""
    if isinstance(tree, Leaf):
        return Leaf(new) if tree.state is old else tree
    return Branch(tree.cond, _relabel(tree.then, old, new), _relabel(tree.else_, old, new))


def find(tree: Tree, operator: str, path: str, description: str = "") -> Mutant:
    """The mutant of ``tree`` made by ``operator`` at ``path`` whose description contains ``description``."""
    for m in mutants(tree):
        if m.operator == operator and m.path == path and description in m.description:
            return m
    raise LookupError(f"mutant={operator!r} at path={path!r} with {description!r}: none")
