"""The feasibility search: a disk passes a gap wider than its diameter and not a narrower one."""

from __future__ import annotations

import pytest

from nav_impl.sim.reachability import reachable
from nav_impl.sim.world import Segment, World


def _wall_with_gap(gap: float) -> World:
    return World(
        (
            Segment(1.0, -3.0, 1.0, -gap / 2),
            Segment(1.0, gap / 2, 1.0, 3.0),
            Segment(-1.0, 3.0, 3.0, 3.0),
            Segment(-1.0, -3.0, 3.0, -3.0),
        )
    )


@pytest.mark.parametrize(("gap", "expected"), [(1.2, True), (0.7, False)])
def test_gap_against_diameter(gap: float, expected: bool) -> None:
    """Radius 0.4 (diameter 0.8): a 1.2 m gap is passable, a 0.7 m gap is not."""
    assert reachable(_wall_with_gap(gap), (0.0, 0.0), (2.0, 0.0), 0.4, margin_m=0.0) is expected


def test_goal_too_close_to_an_obstacle_is_unreachable() -> None:
    """A goal within the radius of a wall cannot be reached by the disk."""
    assert not reachable(World((Segment(2.2, -1.0, 2.2, 1.0),)), (0.0, 0.0), (2.0, 0.0), 0.4)
