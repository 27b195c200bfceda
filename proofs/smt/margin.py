"""A witness's margin to the nearest threshold of the tree, measured and asked of the solver.

A witness that sits exactly on a threshold (D^L = oP1) refutes only by a rounding: under exact
geometry it may take the other branch. Its margin is the smallest |a - b| over every comparison
a op b of the tree, in metres, at the input (and its mirror image, for a mirror question),
measured under exact rational geometry (z3 reals on the exact readings) and in the controller's
doubles (z3's IEEE operations on the same readings). The solver is asked for a witness that
keeps a margin, from the widest rung of ``LADDER`` down, within a small budget. A comparison of
remembered values with constants (a latched side: ``side > 0``) is no threshold: it is decided
exactly whatever the rounding, so it counts in neither the margin nor the question for one.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from fractions import Fraction

import z3

from proofs.smt.claims import Encoding, Question
from proofs.smt.doubles import DoubleArithmetic, DoubleEncoding, fp, to_float
from proofs.smt.reals import RealArithmetic, RealEncoding
from proofs.smt.replay import Witness
from proofs.smt.term import TreeTerm
from spec.derived import eq5_constants
from spec.rules import Bearing, Cmp, Dist, Goal, Reading, Tree, comparisons, cond_text, memory_nodes, walk

#: The margins asked for, widest first (metres); the first that gives a replaying witness wins.
LADDER = (0.10, 0.05, 0.025, 0.01, 0.001)
#: Below this exact margin a witness is knife-edge.
KNIFE_EDGE_M = 0.001
#: Budget of the whole margin search for one property (seconds, in z3 units: proofs.smt.budget), and of one rung.
BUDGET_S = 6.0
RUNG_S = 2.0


def reads_input(x: object) -> bool:
    """Whether a rule-language node reads a sonar, the goal or its bearing (not only memory,
    parameters and constants)."""
    return any(isinstance(y, Dist | Goal | Reading | Bearing) for y in walk(x))


def thresholds(tree: Tree) -> tuple[Cmp, ...]:
    """The comparisons of ``tree`` a rounding of the inputs can move across: those that read an
    input. Memory holds one of its slot's exact values, so ``side > 0`` at side = 0 is no knife-edge."""
    return tuple(c for c in comparisons(tree) if reads_input(c))


def keeps(enc: Encoding, question: Question, margin_m: float) -> z3.BoolRef:
    """Every comparison of the question's tree, at every point it evaluates, is at least
    ``margin_m`` away from equality, in the encoding's own arithmetic."""
    assert question.tree is not None
    terms = list(enc.terms(question.tree))
    if question.mirrored:
        terms += enc.terms(question.tree, mirrored=True)
    out = []
    for t in terms:
        arith, m = t.arith, t.arith.const(margin_m)
        for c in thresholds(question.tree):
            a, b = t.expr(c.a), t.expr(c.b)
            out.append(z3.Or(arith.compare(">=", arith.sub(a, b), m), arith.compare(">=", arith.sub(b, a), m)))
    return z3.And(out)


def _points(tree: Tree, w: Witness, mirrored: bool) -> list[Witness]:
    return [w, w.mirrored(memory_nodes(tree))] if mirrored else [w]


def _remembered(tree: Tree, w: Witness) -> dict[int, float]:
    """What each memory slot the tree reads held at the witness (its initial value when the
    witness names no memory)."""
    return {n.index: (w.memory[n.index] if w.memory else n.initial) for n in memory_nodes(tree)}


def _exact_gaps(tree: Tree, w: Witness) -> list[tuple[float, Cmp]]:
    """|a - b| of every comparison at the witness, exactly (readings as the exact rationals of
    their doubles, Eq. 5 as an exact square root, the memory as the witness remembered it)."""
    enc = RealEncoding(w.params)
    t = TreeTerm(tree, RealArithmetic(enc.point, enc.env, w.params))
    k, c = eq5_constants(w.params)
    pairs = []
    for i, v in enumerate(w.ranges):
        d = Fraction(float(v))
        pairs.append((enc.point.U[i], z3.Sqrt(z3.RealVal(d * d + Fraction(k[i]) + 2 * d * Fraction(c[i])))))
    pairs.append((enc.point.rho, z3.RealVal(Fraction(float(w.rho)))))
    cmps = thresholds(tree)
    diffs = [t.expr(cmp.a) - t.expr(cmp.b) for cmp in cmps]  # makes the memory variables
    pairs += [(enc.env.memory[i], z3.RealVal(Fraction(v))) for i, v in _remembered(tree, w).items() if i in enc.env.memory]
    out = []
    for cmp, diff in zip(cmps, diffs):
        v = z3.simplify(z3.substitute(diff, *pairs))
        v = v.approx(30) if z3.is_algebraic_value(v) else v
        out.append((abs(float(Fraction(v.numerator_as_long(), v.denominator_as_long()))), cmp))
    return out


def _double_gaps(tree: Tree, w: Witness) -> list[tuple[float, Cmp]]:
    """|a - b| of every comparison at the witness, a and b as the controller's doubles (the
    difference of the two doubles taken exactly); inf where either is not finite."""
    enc = DoubleEncoding(w.params, "double", exact=True)
    t = TreeTerm(tree, DoubleArithmetic(enc.point, enc.values, "python"))
    pairs = [*((x, fp(float(v))) for x, v in zip(enc.point.d, w.ranges)), (enc.point.rho, fp(float(w.rho)))]
    arith = t.arith
    pairs += [(arith.memory(i, ()), fp(v)) for i, v in _remembered(tree, w).items()]
    out = []
    for cmp in thresholds(tree):
        a, b = (to_float(z3.simplify(z3.substitute(t.expr(e), *pairs))) for e in (cmp.a, cmp.b))
        gap = abs(float(Fraction(a) - Fraction(b))) if math.isfinite(a) and math.isfinite(b) else math.inf
        out.append((gap, cmp))
    return out


def measure(tree: Tree, w: Witness, mirrored: bool = False) -> tuple[float, float, str]:
    """(exact margin, double margin, the nearest comparison as pseudocode) of a witness."""
    exact = [g for p in _points(tree, w, mirrored) for g in _exact_gaps(tree, p)]
    double = [g for p in _points(tree, w, mirrored) for g in _double_gaps(tree, p)]
    if not exact:
        return math.inf, math.inf, ""
    gap, cmp = min(exact, key=lambda g: g[0])
    return gap, min(g for g, _ in double), cond_text(cmp)


def rungs(first_exact_m: float) -> Sequence[float]:
    """The margins worth asking for above a witness that already keeps ``first_exact_m``."""
    return [m for m in LADDER if m > first_exact_m]
