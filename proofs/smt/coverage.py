"""SUP-BRANCH-COVERAGE: which nodes of the rule tree some realisable input reaches, with witnesses.

A node is reachable exactly when some leaf below it is, so z3 is asked once per leaf, and each
branch inherits the first witness of a leaf below it. ``details`` carries, per node path (as
``spec.rules.nodes`` names them), whether it is reachable and its witness, plus the dead paths,
so the report can print the tree as pseudocode with per-branch coverage.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from proofs.obligation import Outcome
from proofs.results import Verdict
from proofs.smt.claims import Encoding, takes
from proofs.smt.solve import ABSENT, FOUND, UNKNOWN, Answer, ask
from spec.rules import Tree, leaves, nodes


def coverage(tree: Tree, encs: Sequence[Encoding], deadline: float) -> Outcome:
    """Decide reachability of every leaf and derive every branch; proved iff nothing is dead."""
    per_leaf: dict[str, dict[str, Any]] = {}
    troubles: list[tuple[str, Answer]] = []  # leaves neither reached nor proved dead
    for path, leaf in leaves(tree):
        qu = takes(tree, path)
        a = ask(qu, encs, deadline)
        entry: dict[str, Any] = {"reachable": None, "state": leaf.state.value, "witness": None}
        if a.status == FOUND:
            assert a.witness is not None
            entry.update(reachable=True, semantics=a.semantics, witness=a.witness.to_dict())
        elif a.status == ABSENT:
            entry["reachable"] = False
        else:
            troubles.append((path, a))
            entry["status"] = a.status
        per_leaf[path] = entry
    paths: dict[str, dict[str, Any]] = {}
    for path, _node in nodes(tree):
        if path in per_leaf:
            paths[path] = per_leaf[path]
            continue
        below = [(p, e) for p, e in per_leaf.items() if p.startswith(path)]
        hit = next(((p, e) for p, e in below if e["reachable"]), None)
        if hit:
            paths[path] = {"reachable": True, "witness": hit[1]["witness"], "via": hit[0]}
        else:
            undecided = any(e["reachable"] is None for _, e in below)
            paths[path] = {"reachable": None if undecided else False, "witness": None}
    dead = [p for p, e in paths.items() if e["reachable"] is False]
    details = {"paths": paths, "dead": dead}
    n = len(paths)
    if dead:
        return Outcome(Verdict.refuted, {"dead": dead}, f"{len(dead)} of {n} nodes dead: {', '.join(dead)}", details)
    if troubles:
        unknown = all(a.status == UNKNOWN for _, a in troubles)
        message = "; ".join(f"{path}: {a.status} ({a.note})" for path, a in troubles)
        return Outcome(Verdict.unknown if unknown else Verdict.error, message=message, details=details)
    return Outcome(Verdict.proved, message=f"all {n} nodes reachable, one replayed witness each", details=details)
