"""Sonar models on hand-computed geometry: ray, cone, specular, and the composable imperfections."""

from __future__ import annotations

import math

import numpy as np
import pytest

from nav_impl.sim.sonar import scan, sonar_model
from nav_impl.sim.world import Circle, Segment, World
from spec.params import PAPER
from spec.sensors import TABLE_1

WALL_X = 2.0
WALL = World((Segment(WALL_X, -10.0, WALL_X, 10.0),))
ORIGIN = (0.0, 0.0, 0.0)


def _wall_reading(i: int, angle: float) -> float:
    """Distance from sensor i along ``angle`` to the wall x = 2."""
    return (WALL_X - TABLE_1[i].x_m) / math.cos(angle)


def test_ray_reads_the_wall_along_each_axis() -> None:
    """The ray model reads (2 - x_i) / cos(delta_i) for the forward sensors, range_max for the side ones."""
    d = scan(WALL, ORIGIN, PAPER, sonar_model("ray"), None)
    for i in range(1, 7):
        assert math.isclose(d[i], _wall_reading(i, TABLE_1[i].delta_rad), rel_tol=1e-12)
    # |delta_0| = |delta_7| = 1.571 > pi/2: the side rays point slightly backward and never meet the wall.
    assert d[0] == d[7] == PAPER.range_max_m


def test_ray_reads_a_pole_on_its_axis() -> None:
    """A circle whose near face lies d along sensor 0's axis reads d."""
    s = TABLE_1[0]
    d, r = 1.25, 0.1
    c = (s.x_m + (d + r) * math.cos(s.delta_rad), s.y_m + (d + r) * math.sin(s.delta_rad))
    got = scan(World((Circle(c[0], c[1], r),)), ORIGIN, PAPER, sonar_model("ray"), None)
    assert math.isclose(got[0], d, rel_tol=1e-12) and (got[1:] == PAPER.range_max_m).all()


def test_ray_follows_the_robot_pose() -> None:
    """Turning the robot by 90 degrees turns the reading: a wall y = 2 reads like the wall x = 2."""
    rotated = World((Segment(-10.0, WALL_X, 10.0, WALL_X),))
    a = scan(WALL, ORIGIN, PAPER, sonar_model("ray"), None)
    b = scan(rotated, (0.0, 0.0, math.pi / 2), PAPER, sonar_model("ray"), None)
    assert np.allclose(a[1:7], b[1:7], rtol=1e-12)


def test_cone_reads_the_nearest_point_in_its_beam() -> None:
    """The 25 degree cone reads the wall x = 2 at its perpendicular distance when the normal lies in
    the beam (sensors 3, 4 at 10 degrees), else along the beam edge nearest the normal."""
    half = sonar_model("cone").aperture_rad / 2
    d = scan(WALL, ORIGIN, PAPER, sonar_model("cone"), None)
    for i in range(8):
        delta = TABLE_1[i].delta_rad
        edge = 0.0 if abs(delta) <= half else abs(delta) - half
        expected = _wall_reading(i, edge)
        assert math.isclose(
            d[i], min(expected, PAPER.range_max_m) if expected <= PAPER.range_max_m else PAPER.range_max_m, rel_tol=1e-12
        )


def test_cone_is_the_limit_of_dense_rays() -> None:
    """Over many random obstacles the exact cone reading is never above, and within 1 cm of, the
    nearest of 2001 rays spread across the beam."""
    rng = np.random.default_rng(11)
    m = sonar_model("cone")
    half = m.aperture_rad / 2
    for _ in range(60):
        if rng.random() < 0.5:
            world = World((Circle(*rng.uniform(-3, 3, 2), rng.uniform(0.05, 0.5)),))
        else:
            world = World((Segment(*rng.uniform(-3, 3, 4)),))
        if scan(world, ORIGIN, PAPER, sonar_model("ray"), None).min() == 0.0:
            continue
        exact = scan(world, ORIGIN, PAPER, m, None)
        for i, sonar in enumerate(TABLE_1.sonars):
            angles = sonar.delta_rad + np.linspace(-half, half, 2001)
            hits = world.ray_cast(
                np.tile([sonar.x_m, sonar.y_m], (len(angles), 1)), np.stack([np.cos(angles), np.sin(angles)], axis=1)
            ).distance_m
            sampled = min(float(hits.min()), PAPER.range_max_m)
            assert exact[i] <= sampled + 1e-9 and sampled - exact[i] <= 0.01


def test_cone_blind_sliver_between_the_front_beams() -> None:
    """The front beams (10 degrees +- 12.5) leave a sliver on the axis, 33 mm wide 0.24 m ahead of the
    sonars: a 20 mm pole there is unseen by the cone, a 60 mm one is read."""
    thin = scan(World((Circle(0.406, 0.0, 0.010),)), ORIGIN, PAPER, sonar_model("cone"), None)
    wide = scan(World((Circle(0.406, 0.0, 0.030),)), ORIGIN, PAPER, sonar_model("cone"), None)
    assert (thin == PAPER.range_max_m).all() and wide[3] < 0.25 and wide[4] < 0.25


def test_specular_loses_glancing_echoes() -> None:
    """With a 30 degree critical angle the wall echoes to sensors 3, 4 (10 degrees) and not to 2, 5 (30.02 degrees)."""
    d = scan(WALL, ORIGIN, PAPER, sonar_model("specular"), None)
    assert math.isclose(d[3], _wall_reading(3, TABLE_1[3].delta_rad), rel_tol=1e-12)
    assert d[2] == d[5] == d[1] == d[6] == PAPER.range_max_m


def test_specular_circle_echoes_on_axis() -> None:
    """A pole met head-on is at normal incidence, so it echoes even to the specular model."""
    s = TABLE_1[3]
    c = (s.x_m + 1.1 * math.cos(s.delta_rad), s.y_m + 1.1 * math.sin(s.delta_rad))
    d = scan(World((Circle(c[0], c[1], 0.1),)), ORIGIN, PAPER, sonar_model("specular"), None)
    assert math.isclose(d[3], 1.0, rel_tol=1e-12)


def test_beyond_range_reads_range_max() -> None:
    """A wall farther than range_max reads range_max."""
    far = World((Segment(PAPER.range_max_m + 1.0, -10.0, PAPER.range_max_m + 1.0, 10.0),))
    assert (scan(far, ORIGIN, PAPER, sonar_model("ray"), None) == PAPER.range_max_m).all()


def test_min_range_loses_near_echoes() -> None:
    """An echo closer than min_range_m is lost (reads range_max); farther ones are kept."""
    d = scan(WALL, ORIGIN, PAPER, sonar_model("ray", min_range_m=1.95), None)
    assert d[3] == PAPER.range_max_m and d[2] < PAPER.range_max_m


def test_dropout_and_invalid_probabilities() -> None:
    """dropout_prob = 1 reads range_max everywhere; invalid_prob = 1 reads NaN everywhere."""
    rng = np.random.default_rng(0)
    assert (scan(WALL, ORIGIN, PAPER, sonar_model("ray", dropout_prob=1.0), rng) == PAPER.range_max_m).all()
    assert np.isnan(scan(WALL, ORIGIN, PAPER, sonar_model("cone", invalid_prob=1.0), rng)).all()


def test_noise_is_determined_by_the_seed() -> None:
    """The same seed gives the same noisy readings; another seed gives others; all stay in [0, range_max]."""
    m = sonar_model("ray", noise_std_m=0.05)
    a = scan(WALL, ORIGIN, PAPER, m, np.random.default_rng(7))
    b = scan(WALL, ORIGIN, PAPER, m, np.random.default_rng(7))
    c = scan(WALL, ORIGIN, PAPER, m, np.random.default_rng(8))
    assert (a == b).all() and not (a == c).all() and ((a >= 0) & (a <= PAPER.range_max_m)).all()


@pytest.mark.parametrize(
    "overrides", [{"aperture_rad": 4.0}, {"aperture_rad": -0.1}, {"dropout_prob": 1.5}, {"noise_std_m": "x"}, {"bogus": 1}]
)
def test_bad_model_fields_are_rejected(overrides: dict) -> None:
    """A model field out of range, of the wrong type or unknown is an InputError naming it."""
    from spec.errors import InputError

    with pytest.raises(InputError, match=next(iter(overrides))):
        sonar_model("ray", **overrides)
