"""Footprint clearance on hand-computed geometry, and a swept check that cannot tunnel."""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from nav_impl.sim import collision
from nav_impl.sim.collision import MAX_EVALUATIONS, ContactSearchError, Footprint, clearance, first_contact
from nav_impl.sim.kinematics import arc_pose
from nav_impl.sim.world import Circle, Segment, World, box
from spec.params import PAPER

FP = Footprint.of(PAPER)  # x in [-0.22, 0.22], y in [-0.19, 0.19]
TOL = 1e-6


def test_circle_ahead() -> None:
    """A pole of radius 0.1 at (1, 0) is 1 - 0.1 - 0.22 = 0.68 m from the footprint's front."""
    c, owner = clearance(World((Circle(1.0, 0.0, 0.1),)), FP, (0.0, 0.0, 0.0))
    assert math.isclose(c, 0.68, abs_tol=1e-12) and owner == 0


def test_corner_distance() -> None:
    """A pole diagonal from the front-left corner is measured to that corner."""
    c, _ = clearance(World((Circle(0.22 + 0.3, 0.19 + 0.4, 0.05),)), FP, (0.0, 0.0, 0.0))
    assert math.isclose(c, 0.5 - 0.05, abs_tol=1e-12)


def test_rotated_pose() -> None:
    """Turned by 90 degrees the footprint's front faces +y: a pole at (0, 1) is 0.78 - r away."""
    c, _ = clearance(World((Circle(0.0, 1.0, 0.1),)), FP, (0.0, 0.0, math.pi / 2))
    assert math.isclose(c, 1.0 - 0.22 - 0.1, abs_tol=1e-12)


def test_segment_through_the_footprint_touches() -> None:
    """A wall crossing the footprint with both ends far outside has clearance 0."""
    assert clearance(World((Segment(0.0, -5.0, 0.0, 5.0),)), FP, (0.0, 0.0, 0.0))[0] == 0.0


def test_segment_beside_the_footprint() -> None:
    """A wall parallel to the side at y = 0.5 is 0.5 - 0.19 = 0.31 m away."""
    c, _ = clearance(World((Segment(-3.0, 0.5, 3.0, 0.5),)), FP, (0.0, 0.0, 0.0))
    assert math.isclose(c, 0.31, abs_tol=1e-12)


def test_footprint_inside_a_polygon_touches() -> None:
    """A footprint wholly inside a solid box counts as a collision (clearance 0)."""
    assert clearance(World((box(0.0, 0.0, 2.0, 2.0),)), FP, (0.0, 0.0, 0.3))[0] == 0.0


def test_no_tunnelling_through_a_thin_wall() -> None:
    """A 1 mm wall crossed entirely within one tick (clear at both ends) is detected, at the right time."""
    world = World((box(0.5, 0.0, 0.0005, 1.0),))
    v, dt = 10.0, 0.1  # 1 m in one tick: the footprint starts before the wall and ends beyond it
    start, end = (0.0, 0.0, 0.0), arc_pose((0.0, 0.0, 0.0), v, 0.0, dt)
    c0, c1 = clearance(world, FP, start)[0], clearance(world, FP, end)[0]
    assert c0 > 0.2 and c1 > 0.2
    hit = first_contact(world, FP, start, v, 0.0, dt, c0, c1, TOL)
    assert hit is not None and math.isclose(hit.time_s, (0.5 - 0.0005 - 0.22) / v, abs_tol=1e-6)


def test_no_tunnelling_of_a_turning_corner() -> None:
    """A thin pole swept by a rear corner during a pure rotation is detected though both ends are clear."""
    reach = math.hypot(0.22, 0.19)
    a = math.atan2(-0.19, -0.22) + math.pi / 4  # on the corner's circle, 45 degrees ahead of it
    world = World((Circle(reach * math.cos(a), reach * math.sin(a), 0.002),))
    start, end = (0.0, 0.0, 0.0), (0.0, 0.0, math.pi / 2)
    c0, c1 = clearance(world, FP, start)[0], clearance(world, FP, end)[0]
    assert c0 > 0.01 and c1 > 0.01
    hit = first_contact(world, FP, start, 0.0, math.pi / 2 / 0.1, 0.1, c0, c1, TOL)
    assert hit is not None and 0.0 < hit.time_s < 0.1


def test_clear_motion_is_certified() -> None:
    """Driving 3 cm toward a pole 0.68 m away reports no contact."""
    world = World((Circle(1.0, 0.0, 0.1),))
    end = arc_pose((0.0, 0.0, 0.0), 0.3, 0.0, 0.1)
    c0, c1 = clearance(world, FP, (0.0, 0.0, 0.0))[0], clearance(world, FP, end)[0]
    assert first_contact(world, FP, (0.0, 0.0, 0.0), 0.3, 0.0, 0.1, c0, c1, TOL) is None


@settings(max_examples=60)
@given(v=st.floats(-3.0, 3.0), w=st.floats(-6.0, 6.0), px=st.floats(-1.0, 1.0), py=st.floats(-1.0, 1.0), r=st.floats(0.001, 0.05))
def test_swept_check_finds_what_dense_sampling_finds(v: float, w: float, px: float, py: float, r: float) -> None:
    """Whenever 1000 samples of the motion touch a pole, the swept check reports a contact no later."""
    world = World((Circle(px, py, r),))
    c0 = clearance(world, FP, (0.0, 0.0, 0.0))[0]
    if c0 <= TOL:
        return
    end = arc_pose((0.0, 0.0, 0.0), v, w, 0.1)
    hit = first_contact(world, FP, (0.0, 0.0, 0.0), v, w, 0.1, c0, clearance(world, FP, end)[0], TOL)
    touched = [
        k * 0.1 / 1000 for k in range(1001) if clearance(world, FP, arc_pose((0.0, 0.0, 0.0), v, w, k * 0.1 / 1000))[0] <= 0.0
    ]
    if touched:
        assert hit is not None and hit.time_s <= touched[0] + 1e-9
    if hit is not None:
        assert clearance(world, FP, hit.pose)[0] <= TOL


def test_nan_clearance_stops_the_contact_search() -> None:
    """A NaN clearance at an end of the period is a ContactSearchError, not an endless bisection."""
    with pytest.raises(ContactSearchError, match="NaN"):
        first_contact(World((Circle(1.0, 0.0, 0.1),)), FP, (0.0, 0.0, 0.0), 0.3, 0.0, 0.1, math.nan, 0.5, TOL)


def test_contact_search_stops_at_its_evaluation_budget(monkeypatch: pytest.MonkeyPatch) -> None:
    """A clearance that hovers just above the tolerance for the whole period exhausts the budget
    and raises, naming it, instead of bisecting for 2 * period / 1e-9 steps."""
    calls = []
    HOVER = TOL * (1.0 + 1e-12)

    def hover(world: World, fp: Footprint, pose: tuple[float, float, float], solid: bool = True) -> tuple[float, int]:
        calls.append(pose)
        return HOVER, 0

    monkeypatch.setattr(collision, "clearance", hover)
    with pytest.raises(ContactSearchError, match=str(MAX_EVALUATIONS)):
        first_contact(World((Circle(1.0, 0.0, 0.1),)), FP, (0.0, 0.0, 0.0), 0.3, 0.0, 0.1, HOVER, HOVER, TOL)
    assert len(calls) == MAX_EVALUATIONS + 1
