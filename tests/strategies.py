"""Shared hypothesis strategies: raw sonar vectors, including readings exactly at thresholds."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import strategies as st

from nav_impl.geometry import eq5_constants
from nav_impl.regions import param_values
from spec.params import Params


def eq5(d: float, k: float, c: float, rth: float) -> float:
    """The controller's D_i for a raw reading, with the same IEEE operations."""
    return min(math.sqrt(d * d + k + 2.0 * d * c), rth)


def raw_for_distance(params: Params, i: int, target: float) -> list[float]:
    """Raw readings of sensor i whose D_i lands just below, on and just above ``target``."""
    k, c = eq5_constants(params)
    rad = c[i] * c[i] - k[i] + target * target
    if rad < 0:
        return []
    d = -c[i] + math.sqrt(rad)
    if d < 0:
        return []
    out = []
    for step in range(-3, 4):
        x = d
        for _ in range(abs(step)):
            x = math.nextafter(x, math.inf if step > 0 else -math.inf)
        if x >= 0:
            out.append(x)
    return out


def thresholds(params: Params) -> list[float]:
    """Every value a rule compares a distance with: R + D_s, oP1, oP2, R_th and D-bar offsets."""
    v = param_values(params)
    zone = v["robot_radius_m"] + v["security_distance_m"]
    return sorted(
        {zone, v["op1_m"], v["op2_m"], v["threshold_m"], v["dbar_m"], v["op2_m"] + v["dbar_m"], v["op1_m"] + v["dbar_m"]}
    )


def boundary_readings(params: Params) -> list[float]:
    """Raw readings that put some D_i on, or one ulp around, a rule threshold (any sensor)."""
    out = {0.0, params.range_max_m}
    for t in thresholds(params):
        for i in range(len(params.sensors)):
            out.update(raw_for_distance(params, i, t))
    return sorted(out)


def sonar_vectors(params: Params, allow_invalid: bool = False) -> st.SearchStrategy[list[float]]:
    """Raw reading vectors: uniform, near thresholds, repeated values (ties) and optional NaN/inf."""
    n = len(params.sensors)
    per_sensor = [st.sampled_from(raw_for_distance(params, i, t) or [0.0]) for i in range(n) for t in thresholds(params)]
    reading = st.one_of(
        st.floats(0.0, params.range_max_m, allow_nan=False),
        st.sampled_from(boundary_readings(params)),
        *per_sensor[:4],
    )
    if allow_invalid:
        reading = st.one_of(reading, st.sampled_from([math.nan, math.inf, -math.inf, -0.5, -1e-300]))
    tie = st.floats(0.0, params.range_max_m, allow_nan=False).map(lambda x: [x] * n)
    return st.one_of(st.lists(reading, min_size=n, max_size=n), tie)


def random_batch(params: Params, size: int, seed: int) -> np.ndarray:
    """A reproducible batch of raw readings mixing uniform values and threshold readings."""
    rng = np.random.default_rng(seed)
    n = len(params.sensors)
    uni = rng.uniform(0.0, params.range_max_m, (size, n))
    edge = np.array(boundary_readings(params))
    pick = rng.random((size, n)) < 0.4
    uni[pick] = rng.choice(edge, size=int(pick.sum()))
    return uni


# ---- simulator: poses and constant commands (issue 5) ----


def poses(span_m: float = 10.0) -> st.SearchStrategy[tuple[float, float, float]]:
    """Robot poses (X, Y, theta): positions within +-span_m, theta in [-pi, pi]."""
    coord = st.floats(-span_m, span_m, allow_nan=False)
    return st.tuples(coord, coord, st.floats(-math.pi, math.pi, allow_nan=False))


def commands(v_max_mps: float = 1.0, omega_max_radps: float = 2.0) -> st.SearchStrategy[tuple[float, float]]:
    """Constant (v, omega) commands within the given bounds, zero included."""
    return st.tuples(
        st.one_of(st.just(0.0), st.floats(-v_max_mps, v_max_mps)),
        st.one_of(st.just(0.0), st.floats(-omega_max_radps, omega_max_radps)),
    )
