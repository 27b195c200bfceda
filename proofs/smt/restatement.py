"""Whether a supervisor property only restates one rule of a tree, decided by z3 for that tree.

A ``never`` claim ("whenever C, the state is none of S") restates a rule when one leaf decides it:
every input under C, in the property's domain, reaches that one leaf, whose state is not in S. A
tree that keeps that rule has the claim whatever the rest of the tree says, so a refutation by it
shows only a slip in that rule; the mutation score does not count it (``proofs.mutation.kill``).
A claim whose inputs spread over two or more leaves follows from several rules together: it is a
consequence, and the second leaf's witness is the evidence. Both questions are ordinary
questions (``proofs.smt.solve``): a witness replays on the compiled controller before it counts.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from proofs.smt.budget import Budget
from proofs.smt.claims import Encoding, elsewhere, under
from proofs.smt.replay import replay
from proofs.smt.solve import ABSENT, FOUND, ask, ask_witness
from spec.params import Params
from spec.properties import BY_ID, Never, Property
from spec.regions import regions
from spec.rules import Tree
from spec.supervisor import quantities

#: Seconds each of the two questions of one claim may take.
QUESTION_S = 5.0


@dataclass(frozen=True)
class Restatement:
    """What z3 says of one claim: ``restates`` (one leaf decides it), ``consequence`` (two leaves,
    both with replayed witnesses) or ``undetermined`` (a question did not end), and why."""

    claim: str
    reason: str


def _where(path: str) -> str:
    return path or "the root"


def restatement(tree: Tree, claim: Never, encodings: Sequence[Encoding], budget: Budget) -> Restatement:
    """Whether one leaf of ``tree`` decides ``claim`` over the encodings' domain."""
    a = ask_witness(under(tree, claim), encodings, budget.part(QUESTION_S))
    if a.status == ABSENT:
        return Restatement("restates", "no input satisfies its premise, so every tree has it")
    if a.status != FOUND or a.witness is None:
        return Restatement("undetermined", f"no input under its premise found ({a.note or a.status})")
    first = replay(tree, a.witness)
    path = first.scalar_leaf
    b = ask(elsewhere(tree, claim, path), encodings, budget.part(QUESTION_S))
    if b.status == ABSENT:
        return Restatement(
            "restates", f"every input under its premise reaches the one leaf at {_where(path)} ({first.scalar_state.value})"
        )
    if b.status != FOUND or b.witness is None:
        return Restatement("undetermined", f"whether one leaf decides it is unknown ({b.note or b.status})")
    other = replay(tree, b.witness)
    return Restatement(
        "consequence",
        f"inputs under its premise reach the leaves at {_where(path)} ({first.scalar_state.value}) and "
        f"{_where(other.scalar_leaf)} ({other.scalar_state.value})",
    )


@dataclass(frozen=True)
class Labelled:
    """A property's label from its claims', and which of its questions are not shown to need more
    than one rule (restated or undetermined), by the question label its refutations carry: the
    claim's, ``PID/claim`` for a lifted property's."""

    claim: str
    reason: str
    restated: tuple[str, ...]


def label(prop: Property, tree: Tree, params: Params, budget: Budget) -> Labelled:
    """Each claim of ``prop`` (a ``never`` property, or the ``never`` properties a parametric one
    lifts, at ``params``) asked of ``tree``. The property restates when any claim does (a refutation
    by that claim shows a slip in one rule only), is undetermined when any claim is, else it is a
    consequence."""
    from proofs.smt.prove import encodings

    q = quantities(regions(params))
    owned = [(prop, "")] if prop.kind == "never" else [(BY_ID[pid], f"{pid}/") for pid in prop.lifts]
    parts: list[tuple[str, Restatement]] = []
    for p, prefix in owned:
        assert p.claims is not None, p.id
        encs = encodings(p, params)
        parts += [(prefix + c.label, restatement(tree, c, encs, budget)) for c in p.claims(q, len(params.sensors))]
    restated = tuple(key for key, r in parts if r.claim != "consequence")
    for claim in ("restates", "undetermined", "consequence"):
        hit = [f"{key}: {r.reason}" for key, r in parts if r.claim == claim]
        if hit:
            return Labelled(claim, "; ".join(hit), restated)
    raise ValueError(f"{prop.id} has no claim")


__all__ = ["QUESTION_S", "Labelled", "Restatement", "label", "restatement"]
