"""Eq. 9-11: region sets follow the sector geometry; Table 1's rectangle distances are right."""

from __future__ import annotations

import math

import numpy as np
import pytest

from spec.derived import rectangle_distances, zone_m
from spec.params import CORRECTED, PAPER, Params
from spec.regions import regions


def _ray_meets_line(params: Params, i: int, y_line: float) -> tuple[float, np.ndarray]:
    """Solve sensor_i + t u_i = (s, y_line) for (t, s) by linear algebra; return t and the point."""
    s = params.sensors[i]
    u = np.array([math.cos(s.delta_rad), math.sin(s.delta_rad)])
    a = np.array([[u[0], -1.0], [u[1], 0.0]])
    t, _ = np.linalg.solve(a, np.array([-s.x_m, y_line - s.y_m]))
    return float(t), np.array([s.x_m, s.y_m]) + t * u


@pytest.mark.parametrize("params", [PAPER, CORRECTED], ids=["paper", "corrected"])
def test_rectangle_distances_match_first_principles(params: Params) -> None:
    """d-bar_1, d-bar_2 and oP-bar_1, oP-bar_2 equal the ray/tangent-line intersection geometry."""
    zone = zone_m(params)
    t1, p1 = _ray_meets_line(params, 1, zone)
    t2, p2 = _ray_meets_line(params, 2, zone)
    got = rectangle_distances(params)
    assert got.dbar1_m == pytest.approx(t1, rel=1e-12)
    assert got.dbar2_m == pytest.approx(t2, rel=1e-12)
    assert got.op1_m == pytest.approx(float(np.hypot(*p1)), rel=1e-12)
    assert got.op2_m == pytest.approx(float(np.hypot(*p2)), rel=1e-12)


def test_paper_rectangle_numbers() -> None:
    """At the paper's parameters oP-bar_1 ~ 0.427 m and oP-bar_2 ~ 0.651 m (hand computation)."""
    got = rectangle_distances(PAPER)
    assert (round(got.op1_m, 3), round(got.op2_m, 3)) == (0.427, 0.651)


def test_mirror_sensors_give_the_same_distances() -> None:
    """The symmetric forms of Eq. 10 with sensors 6 and 5 give the same d-bar as sensors 1 and 2."""
    zone = zone_m(PAPER)
    for left, right in [(1, 6), (2, 5)]:
        assert _ray_meets_line(PAPER, right, -zone)[0] == pytest.approx(_ray_meets_line(PAPER, left, zone)[0], rel=1e-12)


def test_regions_are_mirror_images() -> None:
    """Mirroring sensor indices maps the left region onto the right and the centre onto itself."""
    reg = regions(PAPER)
    m = PAPER.sensors.mirror_index
    assert sorted(m(i) for i in reg.left) == sorted(reg.right)
    assert sorted(m(i) for i in reg.centre) == sorted(reg.centre)


def test_regions_cover_every_sensor_in_sector_order() -> None:
    """Every sensor lies in some region, and each region's sensors lie within its 60 degree sector."""
    reg = regions(PAPER)
    assert set(reg.left) | set(reg.centre) | set(reg.right) == set(range(len(PAPER.sensors)))
    for idx, (lo, hi) in [
        (reg.left, (math.pi / 6, math.pi / 2)),
        (reg.centre, (-math.pi / 6, math.pi / 6)),
        (reg.right, (-math.pi / 2, -math.pi / 6)),
    ]:
        for i in idx:
            assert lo - 1e-3 <= PAPER.sensors[i].delta_rad <= hi + 1e-3


def test_shared_sensors_sit_on_the_boundary() -> None:
    """Sensors 2 and 5, shared by two regions, sit within Table 1's rounding of the 30 degree line."""
    reg = regions(PAPER)
    assert reg.edge_pair == (2, 5)
    for i in reg.edge_pair:
        assert abs(abs(PAPER.sensors[i].delta_rad) - math.pi / 6) < 1e-3


def _ring(n: int) -> Params:
    """A uniform ring of ``n`` sonars at 0.2 m, sensor k at angle pi - 2 pi k / n (mirror order)."""
    from spec.sensors import SensorArray, Sonar

    angles = [math.pi - k * (2 * math.pi / n) for k in range(n)]
    return CORRECTED.replace(sensors=SensorArray(tuple(Sonar(0.2 * math.cos(a), 0.2 * math.sin(a), 0.2, a) for a in angles)))


def test_uniform_ring_without_boundary_sensors_bounds_the_rectangle_by_the_centre_edge() -> None:
    """A 16-sonar ring (no ray on a sector boundary): edges are the centre's outermost sensors, corners the next outward."""
    reg = regions(_ring(16))
    assert (reg.left, reg.centre, reg.right) == ((4, 5, 6), (7, 8, 9), (10, 11, 12))
    assert (reg.edge_pair, reg.corner_pair) == ((7, 9), (6, 10))
    assert reg.all == tuple(range(16))


def test_rectangle_distances_of_a_ring_are_finite() -> None:
    """Eq. 10-11 give finite, positive oP-bar for the 16-sonar ring (its edge rays leave the x-axis)."""
    got = rectangle_distances(_ring(16))
    assert 0.0 < got.op1_m < math.inf and 0.0 < got.op2_m < math.inf
