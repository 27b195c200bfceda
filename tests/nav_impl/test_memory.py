"""Memory plumbing: a stateful controller's memory is an input and an output of the one pipeline,
and every backend (scalar, numpy, compiled loop, reference simulator) carries it the same way."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from nav_impl.controller import Controller
from nav_impl.fast import jit, loop, vector
from nav_impl.sim.deadlock import Limits
from nav_impl.sim.episode import run_episode
from nav_impl.sim.sonar import sonar_model
from proofs.fuzz.strategies import sonar_vectors
from proofs.fuzz.worlds import FuzzCase, fuzz_cases
from spec.params import CORRECTED
from spec.rules import State

STATEFUL = Controller("corrected-stateful", CORRECTED, "arc", "sector")
MEMORYLESS = Controller("corrected", CORRECTED, "arc", "sector")
LIMITS = Limits(time_limit_s=20.0, stall_s=3.0, progress_window_s=10.0)
#: Blocked ahead, both sides open and equal: the latched side decides the turn.
TIE = [0.6, 0.6, 0.6, 0.45, 0.45, 0.6, 0.6, 0.6]
SLOT_VALUES = st.sampled_from([-1.0, 0.0, 1.0])


def test_memoryless_source_takes_no_memory() -> None:
    """A memoryless pipeline's generated source has no memory argument (its text is unchanged)."""
    assert MEMORYLESS.initial_memory == () and "def run(d, rho, xi):" in MEMORYLESS.program.source


def test_latched_side_decides_a_tie() -> None:
    """On an exact tie with both sides open, the remembered side picks the turn."""
    states = [STATEFUL.decide(TIE, 3.0, 1.0, (m, 1.0)).state for m in (1.0, -1.0)]
    assert states == [State.TurnLeft, State.TurnRight]


def test_a_turn_latches_its_side() -> None:
    """A turn's decision remembers its side (+1 left, -1 right) for the next step."""
    left = STATEFUL.decide(TIE, 3.0, 1.0, (1.0, 1.0))
    right = STATEFUL.decide(TIE, 3.0, 1.0, (-1.0, 1.0))
    assert (left.memory, right.memory) == ((1.0, 1.0), (-1.0, 1.0))


@settings(max_examples=200)
@given(d=sonar_vectors(CORRECTED, allow_invalid=True), rho=st.floats(0.0, 20.0), xi=st.floats(-math.pi, math.pi), m=SLOT_VALUES)
def test_numpy_form_carries_memory_as_the_scalar_form(d: list[float], rho: float, xi: float, m: float) -> None:
    """The batched numpy form picks the scalar form's leaf and next memory for every memory value."""
    r = STATEFUL.program.run(d, rho, xi, (m, -m or 1.0))
    b = STATEFUL.program.batch([d], rho, xi, [[m, -m or 1.0]])
    assert b.memory is not None
    assert (int(b.leaf[0]), tuple(b.memory[0])) == (r.leaf, r.memory)


needs_numba = pytest.mark.skipif(not jit.AVAILABLE, reason="numba is not installed")


@needs_numba
@pytest.mark.xdist_group("numba-loop")
@settings(max_examples=15, deadline=None)
@given(case=fuzz_cases(CORRECTED), seed=st.integers(0, 99))
def test_stateful_episode_replays_bit_for_bit(case: FuzzCase, seed: int) -> None:
    """The compiled loop runs the stateful controller to the reference simulator's Episode, bit for bit."""
    sonar = sonar_model("cone", noise_std_m=0.01)
    args = (STATEFUL, case.world, case.start, case.goal, sonar)
    a, b = run_episode(*args, seed=seed, limits=LIMITS), loop.run_episode(*args, seed=seed, limits=LIMITS)
    assert (a.digest(), a.summary(), a.reason) == (b.digest(), b.summary(), b.reason)


@settings(max_examples=3, deadline=None)
@given(case=fuzz_cases(CORRECTED))
def test_numpy_batch_carries_memory_per_episode(case: FuzzCase) -> None:
    """The numpy lockstep batch (no numba) carries each episode's memory: its row is the reference episode's."""
    lim = Limits(time_limit_s=8.0, stall_s=3.0, progress_window_s=5.0)
    sonar = sonar_model("ray")
    batch = vector.run_batch(STATEFUL, [case.world], [case.start], [case.goal], sonar, limits=lim)
    ep = run_episode(STATEFUL, case.world, case.start, case.goal, sonar, limits=lim)
    assert (batch.outcome[0], batch.ticks[0], tuple(batch.final_pose[0])) == (ep.outcome, ep.ticks, ep.final_pose)


def test_memory_changes_an_episode() -> None:
    """The stateful controller's record differs from one that forgets (memory reset each step) somewhere in its states."""
    d = np.array(TIE)
    forgetful = [STATEFUL.decide(d.tolist(), 3.0, 1.0).state for _ in range(3)]
    latched, mem = [], (-1.0, 1.0)
    for _ in range(3):
        dec = STATEFUL.decide(d.tolist(), 3.0, 1.0, mem)
        latched.append(dec.state)
        mem = dec.memory
    # An exactly symmetric reading turns to the preferred side unlatched; latched right, it keeps turning right.
    assert forgetful == [State.TurnLeft] * 3 and latched == [State.TurnRight] * 3
