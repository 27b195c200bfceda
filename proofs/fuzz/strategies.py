"""The shared hypothesis strategies (and their numpy batch) of the campaigns and the tests.

A raw reading is one of: uniform in [0, range_max]; exactly 0 or range_max; the raw reading
(and its neighbouring doubles) that puts the sensor's D_i (Eq. 5) exactly on a threshold a rule
compares it with (``thresholds``, from the derived constants); or, when asked, an invalid value
(NaN, +-inf, a negative number) that the supervisor's guard must turn into Pause. Robot poses and
constant commands drive the kinematics tests.
"""

from __future__ import annotations

import math

import numpy as np
from hypothesis import strategies as st

from nav_impl.geometry import Array
from spec.derived import eq5_constants, eq5_readings, param_values, zone_m
from spec.params import Params

INVALID = (math.nan, math.inf, -math.inf, -0.5, -1e-300)


def thresholds(params: Params) -> list[float]:
    """Every distance a rule compares a D_i with: R + D_s, oP1, oP2, R_th, and oP1, oP2 plus D-bar
    (where a D-bar comparison between two regions flips with the other region on oP)."""
    v = param_values(params)
    ops = (v["op1_m"], v["op2_m"])
    return sorted({zone_m(params), *ops, v["threshold_m"], *(op + v["dbar_m"] for op in ops)})


def reading_for_distance(params: Params, i: int, distance_m: float) -> float | None:
    """The raw reading d_i >= 0 whose Eq. 5 centre distance is ``distance_m``, or None."""
    k, c = eq5_constants(params)
    roots = eq5_readings(k[i], c[i], distance_m)
    return roots[1] if roots is not None and roots[1] >= 0.0 else None


def readings_at(params: Params, i: int, distance_m: float, ulps: int = 1) -> list[float]:
    """Sensor i's reading for ``distance_m`` and the ``ulps`` doubles either side of it, those in
    [0, range_max]; empty when no reading gets there."""
    d = reading_for_distance(params, i, distance_m)
    if d is None or d > params.range_max_m:
        return []
    out = [d]
    up = down = d
    for _ in range(ulps):
        up, down = math.nextafter(up, math.inf), math.nextafter(down, -math.inf)
        out += [up, down]
    return sorted(x for x in out if 0.0 <= x <= params.range_max_m)


def boundary_readings(params: Params, i: int | None = None, ulps: int = 1) -> list[float]:
    """Readings of sensor i (of every sensor when None) on, and ``ulps`` doubles either side of,
    every threshold; plus 0 and range_max."""
    out = {0.0, params.range_max_m}
    for j in range(len(params.sensors)) if i is None else (i,):
        for t in thresholds(params):
            out.update(readings_at(params, j, t, ulps))
    return sorted(out)


def sensor_reading(params: Params, i: int, allow_invalid: bool = False) -> st.SearchStrategy[float]:
    """One raw reading of sensor i."""
    parts = [st.floats(0.0, params.range_max_m, allow_nan=False), st.sampled_from(boundary_readings(params, i))]
    if allow_invalid:
        parts.append(st.sampled_from(INVALID))
    return st.one_of(*parts)


def sonar_vectors(params: Params, allow_invalid: bool = False, ties: bool = True) -> st.SearchStrategy[list[float]]:
    """Raw reading vectors (Table 1 order), each reading from ``sensor_reading``; with ``ties``,
    also vectors of one repeated reading (every region minimum equal)."""
    n = len(params.sensors)
    vectors = st.tuples(*(sensor_reading(params, i, allow_invalid) for i in range(n))).map(list)
    if not ties:
        return vectors
    return st.one_of(vectors, st.floats(0.0, params.range_max_m, allow_nan=False).map(lambda x: [x] * n))


def random_batch(params: Params, size: int, seed: int) -> Array:
    """A reproducible batch of raw readings mixing uniform values and boundary readings."""
    rng = np.random.default_rng(seed)
    n = len(params.sensors)
    uni = rng.uniform(0.0, params.range_max_m, (size, n))
    edge = np.array(boundary_readings(params, ulps=3))
    pick = rng.random((size, n)) < 0.4
    uni[pick] = rng.choice(edge, size=int(pick.sum()))
    return uni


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
