"""SUP-BRANCH-COVERAGE: which nodes of the rule tree some realisable input reaches, with witnesses.

A node is reachable exactly when some leaf below it is, so z3 is asked once per leaf, and each
branch inherits the first witness of a leaf below it. The details carry one ``NodeCoverage`` per
node path (as ``spec.rules.nodes`` names them) and the dead paths, so the report can print the
tree as pseudocode with per-branch coverage.
"""

from __future__ import annotations

from collections.abc import Sequence

from proofs.obligation import Outcome
from proofs.records import NodeCoverage, SmtDetails, SmtWitness
from proofs.results import Verdict
from proofs.smt.budget import Budget
from proofs.smt.claims import Encoding, takes
from proofs.smt.solve import ABSENT, FOUND, UNKNOWN, Answer, ask_witness
from spec.rules import Tree, leaves, nodes


def _leaf(path: str, state: str, a: Answer) -> NodeCoverage:
    """A leaf's coverage from z3's answer for it (reachable only with a replayed witness)."""
    if a.status == FOUND:
        assert a.witness is not None
        return NodeCoverage(path, True, state, a.semantics, a.witness.inputs())
    if a.status == ABSENT:
        return NodeCoverage(path, False, state)
    return NodeCoverage(path, None, state, status=a.status)


def _branch(path: str, below: Sequence[NodeCoverage]) -> NodeCoverage:
    """A branch's coverage from the leaves below it: the first reached one lends its witness."""
    hit = next((n for n in below if n.reachable), None)
    if hit is not None:
        return NodeCoverage(path, True, witness=hit.witness, via=hit.path)
    undecided = any(n.reachable is None for n in below)
    return NodeCoverage(path, None if undecided else False)


def coverage(tree: Tree, encs: Sequence[Encoding], budget: Budget) -> Outcome:
    """Decide reachability of every leaf and derive every branch; proved iff nothing is dead."""
    per_leaf: dict[str, NodeCoverage] = {}
    troubles: list[tuple[str, Answer]] = []  # leaves neither reached nor proved dead
    for path, leaf in leaves(tree):
        a = ask_witness(takes(tree, path), encs, budget)
        per_leaf[path] = _leaf(path, leaf.state.value, a)
        if a.status not in (FOUND, ABSENT):
            troubles.append((path, a))
    table = tuple(
        per_leaf[path] if path in per_leaf else _branch(path, [n for p, n in per_leaf.items() if p.startswith(path)])
        for path, _node in nodes(tree)
    )
    dead = tuple(n.path for n in table if n.reachable is False)
    details = SmtDetails(questions=len(per_leaf), semantics=tuple(e.semantics for e in encs), coverage=table, dead_paths=dead)
    n = len(table)
    if dead:
        message = f"{len(dead)} of {n} nodes dead: {', '.join(dead)}"
        return Outcome(Verdict.refuted, SmtWitness(dead_paths=dead), message, details)
    if troubles:
        unknown = all(a.status == UNKNOWN for _, a in troubles)
        message = "; ".join(f"{path}: {a.status} ({a.note})" for path, a in troubles)
        return Outcome(Verdict.unknown if unknown else Verdict.error, message=message, details=details)
    return Outcome(Verdict.proved, message=f"all {n} nodes reachable, one replayed witness each", details=details)
