"""Obstacle guards: degenerate circles, segments and polygons are rejected (or, for a closed ring,
cleaned) before they reach the simulator, and whatever is accepted gives finite clearances."""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from nav_impl.sim.collision import Footprint, clearance, first_contact
from nav_impl.sim.world import Circle, Polygon, Segment, World
from spec.errors import InputError
from spec.params import PAPER
from spec.ranges import WORLD

FP = Footprint.of(PAPER)
UNIT = ((2.0, -0.5), (3.0, -0.5), (3.0, 0.5), (2.0, 0.5))


@pytest.mark.parametrize(
    ("vertices", "message"),
    [
        (((2.0, 0.0), (3.0, 0.0), (3.0, 0.0), (2.0, 1.0)), r"^vertices\[2\]=.*repeats vertices\[1\]"),
        (((2.0, 0.0), (3.0, 0.0), (3.0, 1.0), (2.0, 0.0), (2.5, -1.0)), r"^vertices\[3\]=.*repeats vertices\[0\]"),
        (((2.0, 0.0), (3.0, 0.0), (3.0, 1e-9), (2.0, 1.0)), r"^vertices\[2\]=.*closer than"),
        (((2.0, 0.0), (3.0, 0.0), (4.0, 0.0)), r"^vertices\[2\]=.*folds back"),
        (((2.0, 0.0), (3.0, 1.0), (3.0, 0.0), (2.0, 1.0)), r"^vertices\[\d\]=.*crosses or touches"),
        (((2.0, 0.0), (4.0, 0.0), (4.0, 2.0), (3.0, 0.0), (2.0, 2.0)), r"^vertices\[\d\]=.*crosses or touches"),
        (((2.0, 0.0), (3.0, 0.0)), r"^vertices=2"),
        (((2.0, 0.0), (3.0, 0.0), (2.0, 0.0)), r"^vertices=2"),
        (((2.0, 0.0), (3.0, 0.0), (math.nan, 1.0)), r"^vertices\[2\]\[0\]=nan"),
        (((2.0, 0.0), (3.0, 0.0), (2.0, 1e9)), r"^vertices\[2\]\[1\]="),
        (((2.0, 0.0), (3.0, 0.0), (2.5, 1e-13)), r"^vertices=.*area"),
    ],
)
def test_degenerate_polygon_is_rejected_naming_the_vertex(vertices: tuple[tuple[float, float], ...], message: str) -> None:
    """Each kind of degenerate polygon is a one-line InputError naming the offending field."""
    with pytest.raises(InputError, match=message) as err:
        Polygon(vertices)
    assert "\n" not in str(err.value)


def test_closed_ring_is_cleaned_to_the_open_ring() -> None:
    """A last vertex equal to the first is dropped, leaving a valid polygon."""
    assert Polygon((*UNIT, UNIT[0])).vertices_m == UNIT


@pytest.mark.parametrize(
    ("make", "field"),
    [
        (lambda: Circle(1.0, 2.0, 0.0), "radius_m"),
        (lambda: Circle(1.0, 2.0, -0.1), "radius_m"),
        (lambda: Circle(math.inf, 2.0, 0.1), "x_m"),
        (lambda: Circle(1.0, math.nan, 0.1), "y_m"),
        (lambda: Circle(1.0, 2.0, True), "radius_m"),
        (lambda: Segment(1.0, 1.0, 1.0, 1.0), "b"),
        (lambda: Segment(1.0, 1.0, 1.0, 1.0 + 1e-12), "b"),
        (lambda: Segment(1.0, -math.inf, 1.0, 2.0), "ay_m"),
        (lambda: Segment(1.0, 1.0, 1e300, 2.0), "bx_m"),
    ],
)
def test_degenerate_circle_or_segment_is_rejected(make: object, field: str) -> None:
    """A zero or negative radius, a zero-length segment and a non-finite or far coordinate name the field."""
    with pytest.raises(InputError, match=f"^{field}="):
        make()  # type: ignore[operator]


_GRID = st.tuples(st.integers(0, 3), st.integers(0, 3)).map(lambda p: (2.0 + 0.5 * p[0], -1.0 + 0.5 * p[1]))


@settings(max_examples=300, deadline=None)
@given(st.lists(_GRID, min_size=3, max_size=7), st.booleans())
def test_any_polygon_is_rejected_or_gives_finite_clearances(vertices: list[tuple[float, float]], close: bool) -> None:
    """A polygon on a coarse grid (repeats, collinear runs and crossings are common) is either a
    one-line InputError or a world whose clearance is finite and whose contact search ends."""
    ring = tuple(vertices) + ((vertices[0],) if close else ())
    try:
        world = World((Polygon(ring),))
    except InputError as exc:
        assert "\n" not in str(exc)
        return
    c0 = clearance(world, FP, (0.0, 0.0, 0.0))[0]
    c1 = clearance(world, FP, (0.3, 0.0, 0.0))[0]
    assert math.isfinite(c0) and math.isfinite(c1)
    hit = first_contact(world, FP, (0.0, 0.0, 0.0), 3.0, 0.5, 0.1, c0, c1, 1e-6)
    assert hit is None or 0.0 <= hit.time_s <= 0.1


def test_world_ranges_bound_every_coordinate() -> None:
    """A circle at the coordinate bound is accepted, one just past it is not."""
    hi = WORLD["coordinate_m"][1]
    assert Circle(hi, 0.0, 0.1).x_m == hi
    with pytest.raises(InputError, match="^x_m="):
        Circle(math.nextafter(hi, math.inf), 0.0, 0.1)
