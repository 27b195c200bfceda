"""A witness of a stateful tree carries the memory it needs, and replays from it."""

from __future__ import annotations

from proofs.records import SmtWitness
from proofs.results import Verdict
from proofs.smt.prove import decide
from proofs.smt.replay import Witness, replay
from spec.params import CORRECTED
from spec.properties import BY_ID
from spec.rules import State, Tree, memory_nodes
from spec.supervisor import TREES, guard, supervisor_tree
from spec.treefile import controller_from_text

TREE = supervisor_tree("corrected-stateful", CORRECTED)
TIE = (0.6, 0.6, 0.6, 0.45, 0.45, 0.6, 0.6, 0.6)


def test_replay_uses_the_witness_memory() -> None:
    """The same readings replay to the side each witness's memory latched, in both compiled forms."""
    left = replay(TREE, Witness(TIE, 3.0, CORRECTED, memory=(1.0, 1.0)))
    right = replay(TREE, Witness(TIE, 3.0, CORRECTED, memory=(-1.0, 1.0)))
    assert left.both(lambda s: s is State.TurnLeft) and right.both(lambda s: s is State.TurnRight)


def test_mirrored_witness_keeps_its_memory() -> None:
    """Mirroring a witness reverses its readings and keeps what it remembered."""
    w = Witness(TIE, 3.0, CORRECTED, memory=(1.0, 1.0))
    assert w.mirrored().memory == (1.0, 1.0) and w.mirrored().ranges == tuple(reversed(TIE))


def _stateful(mirror_line: str) -> Tree:
    """corrected-stateful's guarded tree with its latched side's mirror line replaced."""
    text = (TREES / "corrected-stateful.toml").read_text().replace("mirror = [1, 0, -1]", mirror_line)
    return guard(controller_from_text(text, "t.toml").tree(CORRECTED), len(CORRECTED.sensors))


def test_mirror_is_proved_with_the_latch_mirrored() -> None:
    """SUP-MIRROR holds for corrected-stateful once its latched side mirrors to the other side (z3 unsat)."""
    assert decide(BY_ID["SUP-MIRROR"], _stateful("mirror = [1, 0, -1]"), CORRECTED, 60.0).verdict is Verdict.proved


def test_mirror_without_the_memory_mirror_is_refuted() -> None:
    """The same tree whose latch keeps its side in the mirror image breaks SUP-MIRROR (a latched witness)."""
    out = decide(BY_ID["SUP-MIRROR"], _stateful(""), CORRECTED, 60.0)
    assert out.verdict is Verdict.refuted and isinstance(out.witness, SmtWitness) and out.witness.inputs is not None
    assert out.witness.inputs.memory[0] in (1.0, -1.0)


def test_mirrored_witness_mirrors_the_latched_side() -> None:
    """Mirroring a witness with the tree's memory nodes maps side 1 to -1 and the preferred side 1 to -1 (Memory.mirror)."""
    slots = memory_nodes(TREE)
    assert Witness(TIE, 3.0, CORRECTED, memory=(1.0, 1.0)).mirrored(slots).memory == (-1.0, -1.0)
