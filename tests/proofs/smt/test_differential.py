"""The z3 terms, the scalar and the numpy controller agree: exactly in doubles, away from rounding in reals."""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator

import numpy as np
import pytest

from nav_impl.compile import CompiledTree
from nav_impl.controller import compiled
from proofs.fuzz.strategies import random_batch, readings_at, thresholds
from proofs.obligation import Outcome
from proofs.records import SmtDetails, SmtWitness
from proofs.smt.evaluate import double_leaf, real_leaf, real_margins
from spec.configs import CONFIGS
from spec.params import Params
from spec.properties import CATALOGUE

Get = Callable[[str, str], Outcome]

#: Per variant; with thresholds, ties, invalid readings and witnesses the three variants give
#: more than 10,000 inputs to the double-semantics comparison.
RANDOM_VECTORS = 2800
UNIFORM = 200  # readings for the real-semantics comparison (each costs exact algebraic arithmetic)


def _witnesses(outcome: Get, variant: str) -> Iterator[tuple[list[float], float]]:
    for p in CATALOGUE:
        out = outcome(p.id, variant)
        found = [out.witness.inputs if isinstance(out.witness, SmtWitness) else None]
        if isinstance(out.details, SmtDetails):
            found += [n.witness for n in out.details.coverage]
        for w in found:
            if w is not None and not w.params.coordinates:
                yield list(w.ranges_m), w.rho_m


def _threshold_vectors(params: Params, rng: np.random.Generator) -> Iterator[list[float]]:
    """Vectors with one D_i on, or one ulp around, each threshold, the rest random."""
    n = len(params.sensors)
    for t in thresholds(params):
        for i in range(n):
            for x in readings_at(params, i, t, ulps=4):
                row = rng.uniform(0.0, params.range_max_m, n)
                row[i] = x
                yield row.tolist()


def _invalid_vectors(params: Params, rng: np.random.Generator) -> Iterator[list[float]]:
    n = len(params.sensors)
    for bad in (math.nan, math.inf, -math.inf, -0.5, -1e-300, -0.0, 1e308, params.range_max_m * 2):
        for i in range(n):
            row = rng.uniform(0.0, params.range_max_m, n)
            row[i] = bad
            yield row.tolist()


def _inputs(outcome: Get, variant: str) -> list[tuple[list[float], float]]:
    params = CONFIGS[variant].params
    rng = np.random.default_rng(17)
    tol = params.goal_tol_m
    rhos = [math.inf, tol, math.nextafter(tol, math.inf), math.nextafter(tol, -math.inf), 0.0, 2.0]
    rows = [r.tolist() for r in random_batch(params, RANDOM_VECTORS, seed=23)]
    rows += list(_threshold_vectors(params, rng))
    rows += [r + r[::-1] for r in (rng.uniform(0.0, params.range_max_m, len(params.sensors) // 2).tolist() for _ in range(50))]
    rows += list(_invalid_vectors(params, rng))
    out = [(r, rhos[i % len(rhos)]) for i, r in enumerate(rows)]
    return out + list(_witnesses(outcome, variant))


def _controller(variant: str) -> CompiledTree:
    return compiled(CONFIGS[variant].variant, CONFIGS[variant].params)


@pytest.mark.slow
@pytest.mark.parametrize("variant", list(CONFIGS))
def test_double_term_agrees_with_both_forms(outcome: Get, variant: str) -> None:
    """On >3,000 inputs per variant (thresholds, ties, invalid readings, every witness) the double term picks
    the scalar form's leaf, and its numpy-min form the batch form's leaf."""
    c = _controller(variant)
    inputs = _inputs(outcome, variant)
    assert len(inputs) > 10_000 / len(CONFIGS)
    z3_py = double_leaf(c.tree, c.params, "python")
    z3_np = double_leaf(c.tree, c.params, "numpy")
    d = np.array([r for r, _ in inputs])
    with np.errstate(over="ignore"):
        batch = c.batch(d, np.array([rho for _, rho in inputs]))
    for (row, rho), b in zip(inputs, batch):
        s = c.scalar(row, rho)
        assert z3_py(row, rho) == s and s == b, (row, rho)
        if not all(0.0 <= x <= c.params.range_max_m for x in row):
            assert z3_np(row, rho) == b, (row, rho)


@pytest.mark.parametrize("variant", list(CONFIGS))
def test_real_term_agrees_away_from_rounding(variant: str) -> None:
    """On uniform readings the real term picks the controller's leaf; where it does not, some comparison
    is within 1e-9 of a tie, i.e. float rounding decided it (the double semantics covers those)."""
    c = _controller(variant)
    params = c.params
    rng = np.random.default_rng(29)
    rows = rng.uniform(0.0, params.range_max_m, (UNIFORM, len(params.sensors))).tolist()
    rows += list(_threshold_vectors(params, rng))[::6]
    leaf, margins = real_leaf(c.tree, params), real_margins(c.tree, params)
    explained = 0
    for i, row in enumerate(rows):
        rho = [math.nextafter(params.goal_tol_m, math.inf), 2.0, params.goal_tol_m][i % 3]
        if leaf(row, rho) != c.scalar(row, rho):
            assert i >= UNIFORM and min(abs(m) for m in margins(row, rho)) < 1e-9, (row, rho)
            explained += 1
    assert explained < len(rows) - UNIFORM
