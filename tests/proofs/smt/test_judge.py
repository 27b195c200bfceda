"""The public command judge (proofs.smt.judge): one judgement for built-in pipelines and black boxes."""

from __future__ import annotations

import numpy as np
import pytest

from proofs.smt.judge import judge, numpy_atoms
from spec.commands import BY_ID, Forbid
from spec.params import Params

PARAMS = Params()


def _rows(*rows: list[float]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    d = np.array(rows, dtype=float)
    return d, np.full(len(rows), 5.0), np.zeros(len(rows))


def test_a_forward_command_is_a_violation_only_where_an_echo_is_in_the_zone() -> None:
    """CMD-NO-FORWARD-IN-ZONE's zone question flags v > 0 with an echo in the zone, not in free space."""
    (zone, _) = BY_ID["CMD-NO-FORWARD-IN-ZONE"].forbids
    rm = PARAMS.range_max_m
    d, rho, xi = _rows([0.05] + [rm] * 7, [rm] * 8)
    j = judge(numpy_atoms(PARAMS), zone, d, rho, xi, np.array([0.2, 0.2]), np.zeros(2))
    assert j.premise.tolist() == [True, False] and j.violated.tolist() == [True, False]


def test_a_pause_premise_is_the_state_the_caller_passes() -> None:
    """CMD-PAUSE-STOP's question holds where the caller says the state was Pause, and only there."""
    (forbid,) = BY_ID["CMD-PAUSE-STOP"].forbids
    d, rho, xi = _rows([1.0] * 8, [1.0] * 8)
    j = judge(numpy_atoms(PARAMS), forbid, d, rho, xi, np.array([0.1, 0.1]), np.zeros(2), pause=np.array([False, True]))
    assert j.violated.tolist() == [False, True]


def test_a_pause_premise_without_a_state_is_refused() -> None:
    """A controller without states (a black box) cannot be judged against a Pause premise."""
    d, rho, xi = _rows([1.0] * 8)
    with pytest.raises(AssertionError):
        judge(numpy_atoms(PARAMS), Forbid("pause", ("pause",), "moves"), d, rho, xi, np.zeros(1), np.zeros(1))
