"""The scalar and numpy compilations of every variant's tree agree exactly, thresholds included."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given

from nav_impl.controller import compiled, compiled_pipeline
from proofs.fuzz.strategies import random_batch, sonar_vectors
from spec.params import CORRECTED, PAPER, Params
from spec.rules import leaves
from spec.supervisor import VARIANTS
from tests.nav_impl.reference import clipped_distance, region_minima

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


PIPE_CASES = [(v, p, law) for v in VARIANTS for p in (PAPER, CORRECTED) for law in ("eq16", "arc")]
PIPE_IDS = [f"{v}-{'paper' if p is PAPER else 'corrected'}-{law}" for v, p, law in PIPE_CASES]


def _same_bits(a: np.ndarray, b: np.ndarray) -> bool:
    return bool(np.array_equal(np.asarray(a, dtype=float).view(np.int64), np.asarray(b, dtype=float).view(np.int64)))


@pytest.mark.parametrize(("variant", "params", "law"), PIPE_CASES, ids=PIPE_IDS)
def test_pipeline_forms_agree_before_the_law(variant: str, params, law: str) -> None:
    """Scalar and numpy pipelines agree bit for bit on leaf, invalid flags, D_i and minima (thresholds, NaN, negatives)."""
    c = compiled_pipeline(variant, params, law, "sector")
    d = random_batch(params, 3000, seed=4)
    d[::7, 2], d[::11, 5], d[::13, 0] = math.nan, -0.25, math.inf
    rho = np.where(np.arange(len(d)) % 5 == 0, params.goal_tol_m, np.inf)
    batch = c.batch(d, rho)
    runs = [c.run(row.tolist(), float(r)) for row, r in zip(d, rho)]
    assert np.array_equal(batch.leaf, [r.leaf for r in runs])
    assert np.array_equal(batch.invalid, [r.invalid for r in runs])
    assert _same_bits(batch.reported, np.array([r.reported for r in runs]))


def test_pipeline_computes_dmin_once() -> None:
    """The generated code computes D_min once: the tree's pause test and Eq. 15 read the same variable."""
    src = compiled_pipeline("corrected", CORRECTED, "eq16", "sector").source
    n = len(CORRECTED.sensors)
    line = next(x for x in src.splitlines() if x.endswith(" = min(" + ", ".join(f"D{i}" for i in range(n)) + ")"))
    var = line.split("=")[0].strip()
    assert src.count("min(" + ", ".join(f"D{i}" for i in range(n)) + ")") == 1
    assert f"({var} < " in src and f"abs({var})" in src  # the pause test and the finite-D_min check of Eq. 15


@pytest.mark.parametrize("params", [PAPER, CORRECTED], ids=["paper", "corrected"])
def test_generated_distances_and_minima_match_the_reference(params: Params) -> None:
    """On 5,000 vectors (40% of readings on or an ulp around a threshold) the generated D_i and
    region minima, in both forms, equal the hand-written reference bit for bit."""
    c = compiled_pipeline("corrected", params, "eq16", "sector")
    d = random_batch(params, 5000, seed=5)
    n = len(params.sensors)
    D = clipped_distance(d, params)
    m = region_minima(D, params)
    want = np.column_stack([D, m.DL, m.DC, m.DR, m.Dmin])
    scalar = np.array([c.run(row.tolist()).reported for row in d])
    assert _same_bits(c.batch(d).reported, want) and _same_bits(scalar, want)
    assert want.shape == (len(d), n + 4)


def test_probe_without_inputs_is_the_batch() -> None:
    """With nothing given, the probe's reported quantities and the picked state's command are the batch's."""
    c = compiled_pipeline("corrected", CORRECTED, "eq16", "sector")
    d = random_batch(CORRECTED, 500, seed=6)
    xi = np.linspace(-math.pi, math.pi, len(d))
    batch, probe = c.batch(d, 1.0, xi), c.probe(d, 1.0, xi)
    states = [c.tree.leaf_states[i] for i in batch.leaf]
    v = np.array([probe.commands[s][0][j] for j, s in enumerate(states)])
    w = np.array([probe.commands[s][1][j] for j, s in enumerate(states)])
    assert _same_bits(probe.reported, batch.reported) and _same_bits(v, batch.v_mps) and _same_bits(w, batch.omega_radps)


def test_probe_given_distances_recomputes_the_minima() -> None:
    """A probe with D_i given reports those D_i and their minima, whatever the readings say."""
    c = compiled_pipeline("corrected", PAPER, "eq16", "sector")
    n = len(PAPER.sensors)
    D = np.linspace(0.1, 1.0, 4 * n).reshape(4, n)
    probe = c.probe(np.zeros((4, n)), given={f"D{i}": D[:, i] for i in range(n)})
    assert _same_bits(probe.reported[:, :n], D) and _same_bits(probe.reported[:, -1], D.min(axis=1))
