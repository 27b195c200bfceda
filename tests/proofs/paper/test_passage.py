"""The narrow passage of a generated world (proofs.paper.passage): its doorway, pocket and leg."""

from __future__ import annotations

import numpy as np

from nav_impl.sim.collision import Footprint, clearance
from proofs.fuzz.paper import world_named
from proofs.paper.passage import LEG_CLEAR_M, doorway, leg_start
from spec import paper
from spec.params import PAPER


def test_doorway_is_the_generators_narrow_one() -> None:
    """The first generated world's doorway is 0.46-0.62 m wide, the template's range."""
    door = doorway(world_named("paper-s0-w000").scenario.world)
    assert 0.46 <= door.width_m <= 0.62


def test_target_is_inside_the_pocket_and_start_is_not() -> None:
    """A run standing at the target entered the pocket; one standing at A did not."""
    door = doorway(world_named("paper-s0-w000").scenario.world)
    at_target = np.array([[paper.TARGET[0], paper.TARGET[1], 0.0]])
    at_start = np.array([list(paper.START_POSE)])
    assert door.entered(at_target) and not door.entered(at_start)


def test_leg_starts_clear_east_of_the_doorway() -> None:
    """The passage leg starts east of the doorway, facing west, with the footprint clear."""
    world = world_named("paper-s0-w000").scenario.world
    start = leg_start(world, PAPER)
    assert start is not None and start[0] > doorway(world).x_m and abs(start[2]) > 3.0
    assert clearance(world, Footprint.of(PAPER), start)[0] >= LEG_CLEAR_M
