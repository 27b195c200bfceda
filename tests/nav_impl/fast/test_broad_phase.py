"""The compiled loop's broad phases against the reference: the sector-indexed sonar scan and the
cached footprint clearance give the reference's values bit for bit, wherever the index or the cache
was built (poses are drawn near obstacle corners and along walls, where a beam grazes or runs
parallel to a wall).
"""

from __future__ import annotations

import math
from types import ModuleType

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from nav_impl.controller import Controller
from nav_impl.fast import jit, loop
from nav_impl.sim.collision import Footprint, clearance
from nav_impl.sim.sonar import SONAR_MODELS, scan, sonar_model
from nav_impl.sim.world import Circle, Segment, World
from proofs.fuzz.worlds import FuzzCase, fuzz_cases
from spec.configs import CONFIGS

CORRECTED = CONFIGS["corrected"]
CTL = Controller(CORRECTED.variant, CORRECTED.params, CORRECTED.law, CORRECTED.policy)

pytestmark = [
    pytest.mark.skipif(not jit.AVAILABLE, reason="numba is not installed"),
    pytest.mark.xdist_group("numba-loop"),
]


def _mod() -> ModuleType:
    return loop._compiled(CTL).mod


@st.composite
def poses_near(draw: st.DrawFn, world: World) -> tuple[float, float, float]:
    """A pose at an obstacle's corner or on a wall's line (offset by a few ulps or centimetres), or anywhere near."""
    pts = [(float(r[0]), float(r[1])) for r in world.segments] + [(float(r[2]), float(r[3])) for r in world.segments]
    pts += [(float(c[0]) + float(c[2]), float(c[1])) for c in world.circles]
    x, y = draw(st.sampled_from(pts)) if pts else (0.0, 0.0)
    dx, dy = draw(st.sampled_from([0.0, 1e-12, -0.03, 0.2, 0.5])), draw(st.sampled_from([0.0, -1e-12, 0.03, -0.2, 0.7]))
    th = draw(st.one_of(st.sampled_from([0.0, math.pi / 2, -math.pi / 2, math.pi, 0.1745, 0.5236]), st.floats(-4.0, 4.0)))
    return x + dx, y + dy, th


def _index_arrays(world: World) -> tuple[np.ndarray, ...]:
    n = world.segments.shape[0] + world.circles.shape[0]
    return (
        np.full(2, np.nan),
        np.empty((128, n), dtype=np.int64),
        np.zeros(128, dtype=np.int64),
        np.zeros(n + 1, dtype=np.int64),
    )


@settings(max_examples=60, deadline=None)
@given(data=st.data(), case=fuzz_cases(CTL.params), sensor=st.sampled_from(SONAR_MODELS))
def test_indexed_scan_reads_what_the_reference_reads(data: st.DataObject, case: FuzzCase, sensor: str) -> None:
    """Along a walk of drawn poses (the index rebuilt only when the robot has moved far enough),
    every compiled scan equals ``sonar.scan`` bit for bit."""
    mod = _mod()
    sonar = sonar_model(sensor)
    params = CTL.params
    pw = loop.PackedWorld.of(case.world)
    mount = loop._mount(params)
    ring = max(math.hypot(float(m[0]), float(m[1])) for m in mount)
    centre, tab, cnt, seen = _index_arrays(case.world)
    out = np.empty(len(params.sensors))
    for _ in range(4):
        x, y, th = data.draw(poses_near(case.world))
        for step in (0.0, 0.1, 0.24):  # within and beyond the index's slack
            p = (x + step, y - step / 2, th + step)
            mod.scan(p[0], p[1], math.cos(p[2]), math.sin(p[2]), pw.segs, pw.circ, mount, loop.sonar_row(sonar),
                     params.range_max_m, ring, np.random.default_rng(0), out, centre, tab, cnt, seen)  # fmt: skip
            ref = scan(case.world, p, params, sonar, None)
            assert np.array_equal(out, ref), (p, out.tolist(), ref.tolist())


def test_a_beam_along_a_wall_line_reads_the_reference() -> None:
    """A side beam lying exactly on a wall's line (edge-on, ill-conditioned) reads what the reference reads."""
    mod = _mod()
    params = CTL.params
    s = params.sensors.sonars[0]  # the left side sonar, at 90 degrees
    world = World(
        (Segment(s.x_m, s.y_m + 1.0, s.x_m, s.y_m + 2.0), Segment(s.x_m, s.y_m - 2.0, s.x_m, s.y_m - 1.0), Circle(1.0, 0.5, 0.1))
    )
    pw = loop.PackedWorld.of(world)
    mount = loop._mount(params)
    ring = max(math.hypot(float(m[0]), float(m[1])) for m in mount)
    for sensor in SONAR_MODELS:
        centre, tab, cnt, seen = _index_arrays(world)
        out = np.empty(len(params.sensors))
        sonar = sonar_model(sensor)
        mod.scan(0.0, 0.0, 1.0, 0.0, pw.segs, pw.circ, mount, loop.sonar_row(sonar), params.range_max_m, ring,
                 np.random.default_rng(0), out, centre, tab, cnt, seen)  # fmt: skip
        assert np.array_equal(out, scan(world, (0.0, 0.0, 0.0), params, sonar, None))


@settings(max_examples=60, deadline=None)
@given(data=st.data(), case=fuzz_cases(CTL.params))
def test_cached_clearance_is_the_reference_clearance(data: st.DataObject, case: FuzzCase) -> None:
    """Along a walk of drawn poses through one cache (rebuilt only when it cannot vouch for the
    result), the compiled clearance and its obstacle equal ``collision.clearance`` (solid=False)."""
    mod = _mod()
    fp = Footprint.of(CTL.params)
    pw = loop.PackedWorld.of(case.world)
    n = pw.segs.shape[0] + pw.circ.shape[0]
    near, lbs, state = np.empty(n, dtype=np.int64), np.empty(n), np.array([np.nan, np.nan, -np.inf, 0.0, 0.0])
    for _ in range(4):
        x, y, th = data.draw(poses_near(case.world))
        for step in (0.0, 0.05, 0.3, 0.9):
            p = (x + step, y + step / 3, th - step)
            got = mod.near_clearance(*p, math.cos(p[2]), math.sin(p[2]), *pw.arrays(), fp.offset_x_m, fp.half_length_m,
                                     fp.half_width_m, near, lbs, state)  # fmt: skip
            assert (float(got[0]), int(got[1])) == clearance(case.world, fp, p, solid=False), p
