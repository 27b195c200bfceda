"""The scalar and numpy compilations of every variant's tree agree exactly, thresholds included."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given

from nav_impl.controller import compiled
from proofs.fuzz.strategies import random_batch, sonar_vectors
from spec.params import CORRECTED, PAPER
from spec.rules import leaves
from spec.supervisor import VARIANTS

CASES = [(v, p) for v in VARIANTS for p in (PAPER, CORRECTED)]
IDS = [f"{v}-{'paper' if p is PAPER else 'corrected'}" for v, p in CASES]


@pytest.mark.parametrize(("variant", "params"), CASES, ids=IDS)
def test_forms_agree_on_a_large_random_batch(variant: str, params) -> None:
    """On 20,000 vectors (40% of readings on or one ulp around a threshold) both forms pick the same leaf."""
    c = compiled(variant, params)
    d = random_batch(params, 20_000, seed=7)
    rho = np.where(np.arange(len(d)) % 5 == 0, params.goal_tol_m, np.inf)
    batch = c.batch(d, rho)
    scalar = np.array([c.scalar(row.tolist(), float(r)) for row, r in zip(d, rho)])
    assert np.array_equal(batch, scalar)


@pytest.mark.parametrize(("variant", "params"), CASES, ids=IDS)
@given(data=sonar_vectors(PAPER, allow_invalid=True))
def test_forms_agree_on_generated_vectors(variant: str, params, data: list[float]) -> None:
    """For any raw vector, including NaN, infinities and negatives, both forms pick the same leaf."""
    c = compiled(variant, params)
    assert c.batch(np.array([data]))[0] == c.scalar(data, math.inf)


@pytest.mark.parametrize(("variant", "params"), CASES, ids=IDS)
def test_random_batch_reaches_many_leaves(variant: str, params) -> None:
    """The agreement batch is not degenerate: it reaches at least half of the tree's leaves."""
    c = compiled(variant, params)
    hit = set(c.batch(random_batch(params, 20_000, seed=7)).tolist())
    assert len(hit) >= len(leaves(c.tree)) // 2
