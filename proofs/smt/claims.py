"""Property encodings: each catalogue property as satisfiability questions about one rule tree.

A question is "is there an input where ...?" with two faces that must agree: a z3 formula in a
given semantics, and a replay test on the compiled controller that decides whether a concrete
witness really shows it. For a safety property the questions ask for a violation (unsat is the
proof); for reachability and coverage they ask for the behaviour itself (sat is the proof).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from typing import Protocol

import z3

from proofs.records import Behaviour
from proofs.smt.replay import Witness, holds, replay
from proofs.smt.term import TreeTerm
from spec.properties import BY_ID, Never, Property
from spec.rules import State, Tree, memory_nodes
from spec.supervisor import Quantities


@dataclass
class Search:
    """What one solver run has learned so far (refinements are per run, not per encoding)."""

    narrowed: bool = False  # a refinement cut below the over-approximation: unsat no longer proves
    bits: dict[int, int] = field(default_factory=dict)  # per sensor: width of the real image enclosure


class Encoding(Protocol):
    """What a semantics offers the property encodings (``RealEncoding``, ``DoubleEncoding``): the
    tree as terms at the input point or at its mirror image (made on first use, so a formula is
    built before the constraints are read), its side constraints, and models made into witnesses."""

    semantics: str

    def terms(self, tree: Tree, mirrored: bool = False) -> list[TreeTerm]: ...
    def constraints(self) -> list[z3.BoolRef]: ...
    def concretize(self, model: z3.ModelRef, search: Search) -> tuple[Witness | None, list[z3.BoolRef]]: ...


@dataclass(frozen=True)
class Question:
    """One satisfiability question about a tree, as a formula and as a replay test."""

    label: str
    formula: Callable[[Encoding], z3.BoolRef]
    shows: Callable[[Witness], bool]
    describe: Callable[[Witness], Behaviour]  # what the witness does, for the report
    tree: Tree | None = None  # the tree whose thresholds a witness's margin is measured to
    mirrored: bool = False  # the question evaluates the tree at the mirror image too


def _states(tree: Tree, w: Witness) -> Behaviour:
    r = replay(tree, w)
    return Behaviour(r.scalar_state.value, r.scalar_leaf)


def never(tree: Tree, claim: Never) -> Question:
    """Is there an input where ``claim.when`` holds and the state is one of ``claim.states``?"""

    def formula(enc: Encoding) -> z3.BoolRef:
        return z3.And([z3.And(t.cond(claim.when), t.is_state(claim.states)) for t in enc.terms(tree)])

    def shows(w: Witness) -> bool:
        return holds(claim.when, w) and replay(tree, w).both(lambda s: s in claim.states)

    return Question(claim.label, formula, shows, lambda w: replace(_states(tree, w), claim=claim.label), tree)


def under(tree: Tree, claim: Never) -> Question:
    """Is there an input where ``claim.when`` holds (whatever the state)?"""

    def formula(enc: Encoding) -> z3.BoolRef:
        return z3.And([t.cond(claim.when) for t in enc.terms(tree)])

    return Question(claim.label, formula, lambda w: holds(claim.when, w), lambda w: _states(tree, w), tree)


def elsewhere(tree: Tree, claim: Never, path: str) -> Question:
    """Is there an input where ``claim.when`` holds and evaluation (both forms) ends at a leaf other than ``path``?"""

    def formula(enc: Encoding) -> z3.BoolRef:
        return z3.And([z3.And(t.cond(claim.when), z3.Not(t.node_conditions()[path])) for t in enc.terms(tree)])

    def shows(w: Witness) -> bool:
        r = replay(tree, w)
        return holds(claim.when, w) and r.scalar_leaf != path and r.batch_leaf != path

    return Question(claim.label, formula, shows, lambda w: _states(tree, w), tree)


def reaches(tree: Tree, state: State) -> Question:
    """Is there an input on which both forms choose ``state``?"""

    def formula(enc: Encoding) -> z3.BoolRef:
        return z3.And([t.is_state(state) for t in enc.terms(tree)])

    return Question(state.value, formula, lambda w: replay(tree, w).both(lambda s: s is state), lambda w: _states(tree, w), tree)


def takes(tree: Tree, path: str) -> Question:
    """Is there an input whose evaluation passes through the node at ``path`` (both forms)?"""

    def formula(enc: Encoding) -> z3.BoolRef:
        return z3.And([t.node_conditions()[path] for t in enc.terms(tree)])

    def shows(w: Witness) -> bool:
        r = replay(tree, w)
        return r.scalar_leaf.startswith(path) and r.batch_leaf.startswith(path)

    return Question(path or "root", formula, shows, lambda w: _states(tree, w), tree)


class _Atoms:
    """Every comparison and Invalid(i) as a free Boolean: the semantics-independent view of a tree."""

    def __init__(self) -> None:
        self._atoms: dict[tuple[str, int, int], z3.BoolRef] = {}

    def dist(self, i: int) -> z3.ArithRef:
        return z3.Real(f"atoms_D{i}")

    def goal(self) -> z3.ArithRef:
        return z3.Real("atoms_rho")

    def param(self, name: str) -> z3.ArithRef:
        return z3.Real(f"atoms_{name}")

    def const(self, value: float) -> z3.ArithRef:
        return z3.Real(f"atoms_{value!r}")

    def add(self, a: z3.ArithRef, b: z3.ArithRef) -> z3.ArithRef:
        return a + b

    def sub(self, a: z3.ArithRef, b: z3.ArithRef) -> z3.ArithRef:
        return a - b

    def minimum(self, args: Sequence[z3.ArithRef]) -> z3.ArithRef:
        return z3.Function(f"atoms_min{len(args)}", *[z3.RealSort()] * (len(args) + 1))(*args)

    def compare(self, op: str, a: z3.ArithRef, b: z3.ArithRef) -> z3.BoolRef:
        key = (op, a.get_id(), b.get_id())
        if key not in self._atoms:
            self._atoms[key] = z3.Bool(f"atom{len(self._atoms)}")
        return self._atoms[key]

    def invalid(self, i: int) -> z3.BoolRef:
        return z3.Bool(f"atoms_invalid{i}")

    def reading(self, i: int) -> z3.ArithRef:
        return z3.Real(f"atoms_d{i}")

    def bearing(self) -> z3.ArithRef:
        return z3.Real("atoms_xi")

    def memory(self, i: int, values: tuple[float, ...]) -> z3.ArithRef:
        return z3.Real(f"atoms_m{i}")

    def mul(self, a: z3.ArithRef, b: z3.ArithRef) -> z3.ArithRef:
        return self.call("mul", [a, b])

    def div(self, a: z3.ArithRef, b: z3.ArithRef) -> z3.ArithRef:
        return self.call("div", [a, b])

    def neg(self, a: z3.ArithRef) -> z3.ArithRef:
        return -a

    def sqrt(self, a: z3.ArithRef) -> z3.ArithRef:
        return self.call("sqrt", [a])

    def abs(self, a: z3.ArithRef) -> z3.ArithRef:
        return self.call("abs", [a])

    def call(self, name: str, args: Sequence[z3.ArithRef]) -> z3.ArithRef:
        return z3.Function(f"atoms_{name}", *[z3.RealSort()] * (len(args) + 1))(*args)


def not_exactly_one(tree: Tree) -> Question:
    """Is there an input on which no rule, or more than one, applies?

    Determinism of a nested if-else does not depend on what its comparisons mean, so z3 checks
    that the leaves' path conditions partition every truth assignment of the comparisons (and
    of Invalid(i)) taken as free Booleans: one answer valid in every semantics. No controller
    run can show a violation, so a model here could never replay (a toolkit error).
    """
    atoms = TreeTerm(tree, _Atoms())
    partition = z3.Not(z3.PbEq([(c, 1) for _, _, c in atoms.leaf_conditions()], 1))
    return Question("exactly-one", lambda enc: partition, lambda w: False, lambda w: _states(tree, w))


def mirror_breaks(tree: Tree) -> Question:
    """Is there an input whose mirror image is not decided as the mirrored state (both forms)?"""

    slots = memory_nodes(tree)

    def formula(enc: Encoding) -> z3.BoolRef:
        # A stateful tree's mirror image remembers the mirror image of its memory (Memory.mirror),
        # over the values its slots may hold (what proofs.smt.bmc proves it keeps to).
        out = []
        for t, tm in zip(enc.terms(tree), enc.terms(tree, mirrored=True)):
            out.append(z3.Or([z3.And(t.is_state(s), z3.Not(tm.is_state(s.mirrored))) for s in State]))
            out += [t.memory_domain(), tm.memory_domain()]
        return z3.And(out)

    def shows(w: Witness) -> bool:
        a, b = replay(tree, w), replay(tree, w.mirrored(slots))
        return b.scalar_state is not a.scalar_state.mirrored and b.batch_state is not a.batch_state.mirrored

    def describe(w: Witness) -> Behaviour:
        return replace(_states(tree, w), mirrored_state=replay(tree, w.mirrored(slots)).scalar_state.value)

    return Question("mirror", formula, shows, describe, tree, mirrored=True)


def _lifted(qu: Question, pid: str) -> Question:
    """``qu`` asked as part of the parametric version of property ``pid``."""

    def describe(w: Witness) -> Behaviour:
        return replace(qu.describe(w), property=pid)

    return replace(qu, label=f"{pid}/{qu.label}", describe=describe)


def questions(prop: Property, tree: Tree, q: Quantities, n_sensors: int) -> list[Question]:
    """The questions of a universal property (kinds never, total, mirror, parametric): a model
    of any of them is a counterexample."""
    match prop.kind:
        case "never":
            assert prop.claims is not None
            return [never(tree, c) for c in prop.claims(q, n_sensors)]
        case "total":
            return [reaches(tree, State.NoRule), not_exactly_one(tree)]
        case "mirror":
            return [mirror_breaks(tree)]
        case "parametric":
            return [_lifted(qu, pid) for pid in prop.lifts for qu in questions(BY_ID[pid], tree, q, n_sensors)]
    raise AssertionError(prop.kind)
