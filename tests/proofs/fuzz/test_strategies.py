"""The fuzzing strategies: valid tasks from every family, and sonar vectors on the thresholds."""

from __future__ import annotations

import math

from hypothesis import find, given, settings
from hypothesis import strategies as st

from nav_impl.sim.collision import Footprint, clearance
from nav_impl.sim.sonar import scan, sonar_model
from nav_impl.sim.world import World
from proofs.fuzz.strategies import boundary_readings, reading_for_distance, readings_at, sonar_vectors, thresholds
from proofs.fuzz.worlds import FAMILIES, START_MARGIN_M, FuzzCase, echo_poles, fuzz_cases
from spec.configs import CONFIGS
from tests.nav_impl.reference import center_distance

PARAMS = CONFIGS["corrected"].params


@settings(max_examples=60)
@given(case=fuzz_cases(PARAMS))
def test_cases_start_clear_and_keep_the_goal_clear(case: FuzzCase) -> None:
    """Every drawn case starts with the footprint clear of obstacles and leaves the goal clear."""
    fp = Footprint.of(PARAMS)
    assert case.family in FAMILIES
    assert clearance(case.world, fp, case.start)[0] > START_MARGIN_M
    assert float(case.world.distance_to_points(case.goal[0], case.goal[1])) > fp.reach_m


@given(i=st.integers(0, 7), data=st.data())
def test_boundary_readings_hit_the_thresholds(i: int, data: st.DataObject) -> None:
    """Each boundary reading's Eq. 5 distance lies on a threshold (within a few ulps), or is 0 / range_max."""
    d = data.draw(st.sampled_from(boundary_readings(PARAMS, i)))
    if d in (0.0, PARAMS.range_max_m):
        return
    D = float(center_distance([d if j == i else 1.0 for j in range(8)], PARAMS)[i])
    assert min(abs(D - t) for t in thresholds(PARAMS)) < 1e-12


@given(v=sonar_vectors(PARAMS, allow_invalid=True))
def test_sonar_vectors_have_one_reading_per_sensor(v: list[float]) -> None:
    """Vectors have eight readings, each in [0, range_max] or one of the invalid values."""
    assert len(v) == 8
    assert all((0.0 <= x <= PARAMS.range_max_m) or not math.isfinite(x) or x < 0 for x in v)


@given(i=st.integers(0, 7), data=st.data(), heading=st.floats(-math.pi, math.pi), r=st.floats(0.01, 0.15))
def test_an_echo_pole_is_read_at_its_distance(i: int, data: st.DataObject, heading: float, r: float) -> None:
    """A pole placed for reading d of sensor i (boundary readings included) is read as d by the ray model."""
    d = data.draw(st.sampled_from([x for x in boundary_readings(PARAMS, i) if 0.1 <= x < PARAMS.range_max_m]))
    pole = echo_poles(PARAMS, [d if j == i else PARAMS.range_max_m for j in range(8)], heading, r)
    got = scan(World(tuple(pole)), (0.0, 0.0, heading), PARAMS, sonar_model("ray"), None)
    assert math.isclose(got[i], d, rel_tol=1e-9, abs_tol=1e-12)


def test_readings_at_a_threshold_stay_in_the_sensor_range() -> None:
    """The reading for a threshold and its ulps either side all lie in [0, range_max], the reading itself included."""
    for i in range(8):
        for t in thresholds(PARAMS):
            near = readings_at(PARAMS, i, t, ulps=2)
            assert len(near) == 5 and all(0.0 <= x <= PARAMS.range_max_m for x in near)
            assert reading_for_distance(PARAMS, i, t) == near[2]


def test_sonar_vectors_include_ties() -> None:
    """Some drawn vector repeats one reading on every sensor (all region minima equal)."""
    v = find(sonar_vectors(PARAMS), lambda v: len(set(v)) == 1 and v[0] > 0.0)
    assert len(v) == 8
