"""A witness of a stateful tree carries the memory it needs, and replays from it."""

from __future__ import annotations

from proofs.smt.replay import Witness, replay
from spec.params import CORRECTED
from spec.rules import State
from spec.supervisor import supervisor_tree

TREE = supervisor_tree("corrected-stateful", CORRECTED)
TIE = (0.6, 0.6, 0.6, 0.45, 0.45, 0.6, 0.6, 0.6)


def test_replay_uses_the_witness_memory() -> None:
    """The same readings replay to the side each witness's memory latched, in both compiled forms."""
    left = replay(TREE, Witness(TIE, 3.0, CORRECTED, memory=(1.0,)))
    right = replay(TREE, Witness(TIE, 3.0, CORRECTED, memory=(-1.0,)))
    assert left.both(lambda s: s is State.TurnLeft) and right.both(lambda s: s is State.TurnRight)


def test_mirrored_witness_keeps_its_memory() -> None:
    """Mirroring a witness reverses its readings and keeps what it remembered."""
    w = Witness(TIE, 3.0, CORRECTED, memory=(1.0,))
    assert w.mirrored().memory == (1.0,) and w.mirrored().ranges == tuple(reversed(TIE))
