"""Invalid readings (NaN, +-inf, negative) give Pause, in every position, scalar and numpy."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from nav_impl.controller import Controller
from proofs.fuzz.strategies import sonar_vectors
from spec.configs import CONFIGS
from spec.rules import State

BAD = [math.nan, math.inf, -math.inf, -0.01, -1e-300]


@pytest.mark.parametrize("name", list(CONFIGS))
@given(data=sonar_vectors(CONFIGS["corrected"].params), pos=st.integers(0, 7), bad=st.sampled_from(BAD))
def test_any_invalid_reading_pauses(name: str, data: list[float], pos: int, bad: float) -> None:
    """Replacing any one reading with an invalid value makes both forms answer Pause."""
    cfg = CONFIGS[name]
    ctl = Controller(cfg.variant, cfg.params, law=cfg.law)
    data = list(data)
    data[pos] = bad
    dec = ctl.decide(data)
    assert dec.state is State.Pause and ctl.states(np.array([data]))[0] == State.Pause.code
    assert pos in dec.invalid and (dec.v_mps, dec.omega_radps) == (0.0, 0.0)


@pytest.mark.parametrize("name", list(CONFIGS))
def test_nan_first_and_last_both_pause(name: str) -> None:
    """Python's min(nan, x) and min(x, nan) differ; the controller pauses either way."""
    cfg = CONFIGS[name]
    ctl = Controller(cfg.variant, cfg.params)
    free = [3.0] * 8
    for pos in (0, 7):
        v = list(free)
        v[pos] = math.nan
        assert ctl.decide(v).state is State.Pause


def test_negative_zero_is_a_valid_reading() -> None:
    """-0.0 is a reading of zero distance (valid, and inside the security zone): Pause, not invalid."""
    ctl = Controller("corrected", CONFIGS["corrected"].params)
    dec = ctl.decide([-0.0] + [3.0] * 7)
    assert dec.state is State.Pause and dec.invalid == ()


def test_valid_free_vector_moves() -> None:
    """Sanity for the tests above: an all-clear vector is not paused."""
    cfg = CONFIGS["corrected"]
    assert Controller(cfg.variant, cfg.params).decide([4.0] * 8).state is State.Forward


@pytest.mark.parametrize("name", list(CONFIGS))
@pytest.mark.parametrize("rho", [math.nan, -1.0])
def test_broken_goal_distance_pauses(name: str, rho: float) -> None:
    """A NaN or negative goal distance pauses both forms, even in free space."""
    cfg = CONFIGS[name]
    ctl = Controller(cfg.variant, cfg.params)
    assert ctl.decide([4.0] * 8, rho).state is State.Pause
    assert ctl.states(np.full((1, 8), 4.0), np.array([rho]))[0] == State.Pause.code
