"""The bounded check of a stateful controller's memory on static readings (proofs.smt.bmc)."""

from __future__ import annotations

from dataclasses import replace

import pytest

from proofs.results import Verdict
from proofs.smt.bmc import CHECKS, check
from spec.params import CORRECTED
from spec.pipeline import pipeline
from spec.rules import Const, State

STATEFUL = pipeline("corrected-stateful", CORRECTED, "arc", "sector")


@pytest.mark.parametrize("name", CHECKS)
def test_stateful_variant_passes_every_bounded_check(name: str) -> None:
    """corrected-stateful's latch makes no ping-pong, never holds a Pause and stays in its domain (z3 unsat)."""
    assert check(STATEFUL, CORRECTED, name, ticks=4).verdict is Verdict.proved


def test_a_toggling_latch_is_refuted_as_turn_pingpong() -> None:
    """A latch that remembers the opposite side of each turn flips TurnLeft/TurnRight on a tie: refuted."""
    slot = STATEFUL.memory[0]
    nxt = list(slot.next)
    nxt[State.TurnLeft.code], nxt[State.TurnRight.code] = Const(-1.0), Const(1.0)
    toggling = replace(STATEFUL, memory=(replace(slot, next=tuple(nxt)),))
    r = check(toggling, CORRECTED, "no-turn-pingpong", ticks=3)
    assert r.verdict is Verdict.refuted and ("TurnLeft -> TurnRight" in r.detail or "TurnRight -> TurnLeft" in r.detail)


def test_a_latch_outside_its_values_is_refuted() -> None:
    """A next memory outside the slot's declared values is refuted by the domain check."""
    slot = STATEFUL.memory[0]
    nxt = list(slot.next)
    nxt[State.TurnLeft.code] = Const(2.0)
    bad = replace(STATEFUL, memory=(replace(slot, next=tuple(nxt)),))
    assert check(bad, CORRECTED, "memory-in-domain", ticks=2).verdict is Verdict.refuted
