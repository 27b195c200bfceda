"""The bounded check of a stateful controller's memory on static readings (proofs.smt.bmc)."""

from __future__ import annotations

from dataclasses import replace

import pytest

from nav_impl.compile import compile_pipeline
from proofs.results import Verdict
from proofs.run.catalogue import proof_obligations
from proofs.smt.bmc import CHECKS, STATEMENTS, check, replays
from proofs.smt.margin import _exact_gaps, reads_input
from proofs.smt.replay import Witness
from spec.configs import select
from spec.params import CORRECTED
from spec.pipeline import Pipeline, pipeline
from spec.rules import Const, State

STATEFUL = pipeline("corrected-stateful", CORRECTED, "arc", "sector")


@pytest.mark.parametrize("name", CHECKS)
def test_stateful_variant_passes_every_bounded_check(name: str) -> None:
    """corrected-stateful's latch makes no ping-pong, never holds a Pause and stays in its domain (z3 unsat)."""
    assert check(STATEFUL, CORRECTED, name, ticks=4).verdict is Verdict.proved


def _remembering(pipe: Pipeline, changes: dict[State, float]) -> Pipeline:
    """``pipe`` whose first memory slot (the latched side) holds ``changes[state]`` after a decision in that state."""
    slot = pipe.memory[0]
    nxt = [Const(changes[s]) if s in changes else e for s, e in zip(State, slot.next)]
    commands = tuple(replace(c, memory=(nxt[c.state.code], *c.memory[1:])) for c in pipe.commands)
    return replace(pipe, memory=(replace(slot, next=tuple(nxt)), *pipe.memory[1:]), commands=commands)


def test_a_toggling_latch_is_refuted_as_turn_pingpong() -> None:
    """A latch that remembers the opposite side of each turn flips TurnLeft/TurnRight on a tie: refuted."""
    toggling = _remembering(STATEFUL, {State.TurnLeft: -1.0, State.TurnRight: 1.0})
    r = check(toggling, CORRECTED, "no-turn-pingpong", ticks=3)
    assert r.verdict is Verdict.refuted and ("TurnLeft -> TurnRight" in r.detail or "TurnRight -> TurnLeft" in r.detail)


def test_a_latch_outside_its_values_is_refuted() -> None:
    """A next memory outside the slot's declared values is refuted by the domain check."""
    bad = _remembering(STATEFUL, {State.TurnLeft: 2.0})
    assert check(bad, CORRECTED, "memory-in-domain", ticks=2).verdict is Verdict.refuted


def test_bounded_checks_are_obligations_of_stateful_configurations_only() -> None:
    """prove's catalogue has one BMC-* obligation per bounded check for each stateful configuration, none for a memoryless one."""
    obs = [o for o in proof_obligations(select("all")) if o.id.startswith("BMC-")]
    stateful = {"corrected-stateful", "corrected-stateful-dsred"}
    assert sorted(o.id for o in obs) == sorted(oid for oid, _ in STATEMENTS.values() for _ in stateful)
    assert {o.variant for o in obs} == stateful and {o.kind for o in obs} == {"smt"}


def test_a_refutation_replays_on_the_compiled_pipeline() -> None:
    """A toggling latch's turn ping-pong, decoded to raw readings, replays on its compiled pipeline."""
    toggling = _remembering(STATEFUL, {State.TurnLeft: -1.0, State.TurnRight: 1.0})
    r = check(toggling, CORRECTED, "no-turn-pingpong", ticks=3)
    trace = replays(compile_pipeline(toggling, CORRECTED), r)
    assert "TurnLeft -> TurnRight" in trace or "TurnRight -> TurnLeft" in trace


def test_a_refutation_keeps_clear_of_every_parameter_threshold() -> None:
    """A refutation's static readings sit off every threshold against a parameter (D_min = R + D_s exactly would
    round either way), so the turn ping-pong it shows replays on the compiled pipeline."""
    toggling = _remembering(STATEFUL, {State.TurnLeft: -1.0, State.TurnRight: 1.0})
    r = check(toggling, CORRECTED, "no-turn-pingpong", ticks=3)
    w = Witness(r.ranges, r.rho, CORRECTED, memory=r.memory)
    gaps = [g for g, c in _exact_gaps(toggling.tree, w) if not (reads_input(c.a) and reads_input(c.b))]
    assert r.verdict is Verdict.refuted and min(gaps) >= 1e-10
    assert "TurnLeft -> TurnRight" in replays(compile_pipeline(toggling, CORRECTED), r) or "TurnRight -> TurnLeft" in replays(
        compile_pipeline(toggling, CORRECTED), r
    )
