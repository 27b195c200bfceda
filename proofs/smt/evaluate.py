"""The z3 terms of a tree evaluated on concrete inputs, by substitution and z3's own simplifier.

This is how the differential tests hold the z3 compilers to the controller: z3 folds its IEEE
operations with its own software floats and its real operations with exact algebraic numbers,
so agreement with the scalar and numpy forms is agreement between independent implementations.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from fractions import Fraction

import z3

from proofs.smt.doubles import FLAVOURS, DoubleEncoding, fp, memory_variable
from proofs.smt.reals import RealArithmetic, RealEncoding
from proofs.smt.term import TreeTerm
from spec.derived import eq5_constants
from spec.params import Params
from spec.rules import Tree, comparisons, memory_nodes

Leaf = Callable[[Sequence[float], float], int]


def substituter(term: z3.ExprRef, sources: Sequence[z3.ExprRef]) -> Callable[[Sequence[z3.ExprRef]], z3.ExprRef]:
    """``term`` with ``sources`` replaced by values, simplified (z3.substitute minus its per-call
    sort checks, which cost more than the simplification; the sorts are fixed here)."""
    ctx, n = term.ctx, len(sources)
    src = (z3.Ast * n)(*[x.as_ast() for x in sources])

    def run(values: Sequence[z3.ExprRef]) -> z3.ExprRef:
        dst = (z3.Ast * n)(*[v.as_ast() for v in values])
        return z3.simplify(z3.ExprRef(z3.Z3_substitute(ctx.ref(), term.as_ast(), n, src, dst), ctx))

    return run


def double_leaf(tree: Tree, params: Params, flavour: str = "python") -> Leaf:
    """Leaf index the double-semantics term picks, with Eq. 5 as z3 floating-point operations."""
    enc = DoubleEncoding(params, "double", exact=True)
    p = enc.point
    # A stateful tree is evaluated from its initial memory, as the controller starts.
    slots = memory_nodes(tree)
    memory = [memory_variable(n.index) for n in slots]
    initial = [fp(float(n.initial)) for n in slots]
    run = substituter(enc.terms(tree)[FLAVOURS.index(flavour)].leaf_index(), [*p.d, p.rho, *memory])

    def leaf(ranges: Sequence[float], rho: float) -> int:
        return run([*(fp(float(v)) for v in ranges), fp(float(rho)), *initial]).as_long()

    return leaf


def _real_pairs(enc: RealEncoding, params: Params, ranges: Sequence[float], rho: float) -> list[tuple[z3.ExprRef, z3.ExprRef]]:
    k, c = eq5_constants(params)
    pairs: list[tuple[z3.ExprRef, z3.ExprRef]] = []
    for i, v in enumerate(ranges):
        d = Fraction(float(v))
        pairs.append((enc.point.U[i], z3.Sqrt(z3.RealVal(d * d + Fraction(k[i]) + 2 * d * Fraction(c[i])))))
    return [*pairs, (enc.point.rho, z3.RealVal(Fraction(float(rho))))]


def _initial_memory(enc: RealEncoding, tree: Tree) -> list[tuple[z3.ExprRef, z3.ExprRef]]:
    """Each memory variable the terms made, at its slot's initial value (what the controller's
    first decision reads)."""
    return [(enc.env.memory[n.index], z3.RealVal(Fraction(n.initial))) for n in memory_nodes(tree) if n.index in enc.env.memory]


def real_leaf(tree: Tree, params: Params) -> Leaf:
    """Leaf index the real-semantics term picks for finite readings in [0, range_max] and rho (a
    stateful tree from its initial memory)."""
    enc = RealEncoding(params)
    term = enc.terms(tree)[0].leaf_index()
    memory = _initial_memory(enc, tree)

    def leaf(ranges: Sequence[float], rho: float) -> int:
        return z3.simplify(z3.substitute(term, *_real_pairs(enc, params, ranges, rho), *memory)).as_long()

    return leaf


def real_margins(tree: Tree, params: Params) -> Callable[[Sequence[float], float], list[float]]:
    """For every comparison a op b in the tree, the exact a - b (as the nearest double) on an input."""
    enc = RealEncoding(params)
    t = TreeTerm(tree, RealArithmetic(enc.point, enc.env, params))
    diffs = [t.expr(a.a) - t.expr(a.b) for a in comparisons(tree)]
    memory = _initial_memory(enc, tree)

    def margins(ranges: Sequence[float], rho: float) -> list[float]:
        pairs = [*_real_pairs(enc, params, ranges, rho), *memory]
        out = []
        for dterm in diffs:
            v = z3.simplify(z3.substitute(dterm, *pairs))
            v = v.approx(30) if z3.is_algebraic_value(v) else v
            out.append(float(Fraction(v.numerator_as_long(), v.denominator_as_long())))
        return out

    return margins
