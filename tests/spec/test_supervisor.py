"""Safety properties a safety engineer states without reading the rules, checked numerically.

The z3 proofs cover all inputs; these run the compiled controller on generated vectors as a
cheap second line of evidence and document the intended behaviour of each variant.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given

from nav_impl.controller import compiled
from proofs.fuzz.strategies import random_batch, sonar_vectors
from spec.derived import eq5_constants, param_values, zone_m
from spec.params import CORRECTED, PAPER
from spec.rules import State, pseudocode
from spec.supervisor import VARIANTS, supervisor_tree

D_OF = np.vectorize(lambda d, k, c, r: min(math.sqrt(d * d + k + 2.0 * d * c), r))


@pytest.mark.parametrize("variant", VARIANTS)
@given(data=sonar_vectors(PAPER))
def test_pause_inside_security_zone(variant: str, data: list[float]) -> None:
    """Whenever some D_i < R + D_s, every variant answers Pause (never Forward, never a turn)."""
    c = compiled(variant, PAPER)
    D = [min(math.sqrt(d * d + k + 2 * d * c), PAPER.threshold_m) for d, k, c in zip(data, *eq5_constants(PAPER))]
    if min(D) < zone_m(PAPER):
        assert c.state(data) is State.Pause


@pytest.mark.parametrize("variant", VARIANTS)
def test_pause_at_goal(variant: str) -> None:
    """With the goal within tolerance, every variant pauses even in free space."""
    c = compiled(variant, PAPER)
    assert c.state([4.0] * 8, PAPER.goal_tol_m) is State.Pause


def test_corrected_is_mirror_symmetric_on_a_batch() -> None:
    """Reversing the sonar vector swaps TurnLeft and TurnRight and keeps every other state."""
    c = compiled("corrected", CORRECTED)
    d = random_batch(CORRECTED, 20_000, seed=11)
    a = c.batch_states(d)
    b = c.batch_states(d[:, ::-1])
    mirrored = np.array([State.from_code(x).mirrored.code for x in a])
    assert np.array_equal(mirrored, b)


def test_corrected_never_turns_into_a_blocked_side() -> None:
    """With only the left region below oP1 the corrected variant never turns left (and mirrored)."""
    c = compiled("corrected", CORRECTED)
    op1 = param_values(CORRECTED)["op1_m"]
    d = random_batch(CORRECTED, 20_000, seed=3)
    s = c.batch_states(d)
    k, cc = (np.array(v) for v in eq5_constants(CORRECTED))
    D = np.minimum(np.sqrt(d * d + k + 2.0 * d * cc), CORRECTED.threshold_m)
    DL, DR = D[:, [0, 1, 2]].min(1), D[:, [5, 6, 7]].min(1)
    assert not np.any((s == State.TurnLeft.code) & (DL < op1) & (DR >= op1))
    assert not np.any((s == State.TurnRight.code) & (DR < op1) & (DL >= op1))


def test_printed_pseudocode_lists_every_leaf() -> None:
    """The printed pseudocode has one 'state =' line per leaf of the tree."""
    tree = supervisor_tree("printed", PAPER)
    lines = [t for _, t in pseudocode(tree) if "state =" in t]
    from spec.rules import leaves

    assert len(lines) == len(leaves(tree))
