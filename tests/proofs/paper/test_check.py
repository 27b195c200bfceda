"""The checker of Section 4's constraints on worlds and runs."""

from __future__ import annotations

import numpy as np

from nav_impl.sim.episode import Episode
from nav_impl.sim.scenario import Scenario, shipped_scenario
from nav_impl.sim.world import World
from proofs.paper.check import check_run, check_world, holds
from proofs.records import ConstraintStatus
from spec import paper
from spec.params import PAPER


def _status(checks: tuple, cid: str) -> ConstraintStatus:
    return next(c.status for c in checks if c.id == cid)


def test_shipped_world_satisfies_every_world_constraint() -> None:
    """nav_impl/scenarios/paper.json passes every world constraint that is not an estimate."""
    assert holds(check_world(shipped_scenario("paper"), PAPER))


def test_empty_world_has_no_passage() -> None:
    """A world without obstacles fails the narrow passage, the dense zone and the surrounded target."""
    checks = check_world(Scenario(World(()), paper.START_POSE, paper.TARGET), PAPER)
    for cid in ("PAPER-ZONE-CD-PASSAGE", "PAPER-ZONE-BC-DENSE", "PAPER-ZONE-DE-SURROUNDED"):
        assert _status(checks, cid) is ConstraintStatus.fails


def test_world_check_leaves_run_constraints_not_applicable() -> None:
    """Asked of a world, every run constraint is not applicable."""
    checks = check_world(shipped_scenario("paper"), PAPER)
    assert all(c.status is ConstraintStatus.not_applicable for c in checks if c.applies_to == "run")


def _episode(v: float, time_s: float, final: tuple[float, float, float]) -> Episode:
    n = int(round(time_s / 0.1))
    xs = np.linspace(0.0, final[0], n + 1)
    ys = np.linspace(0.0, final[1], n + 1)
    poses = np.column_stack([xs, ys, np.full(n + 1, final[2])])
    return Episode(
        outcome="reached",
        reason="test",
        time_s=time_s,
        final_pose=final,
        min_clearance_m=1.0,
        contact=None,
        stagnation_s=0.0,
        times_s=np.arange(n + 1) * 0.1,
        poses=poses,
        clearance_m=np.ones(n + 1),
        commands=np.column_stack([np.full(n, v), np.zeros(n)]),
        states=("Forward",) * n,
        readings=np.full((n, 8), 4.0),
    )


def test_paper_like_run_holds_every_run_constraint() -> None:
    """A run that ends at the paper's pose after 72 s, forward only and within the bounds, holds every run constraint."""
    checks = check_run(_episode(0.1, 72.0, paper.FINAL_POSE), PAPER)
    assert all(c.status is ConstraintStatus.holds for c in checks if c.applies_to == "run")


def test_backward_command_fails_forward_only() -> None:
    """A run with a negative commanded v fails forward-only steering."""
    assert _status(check_run(_episode(-0.1, 72.0, paper.FINAL_POSE), PAPER), "RUN-FORWARD-ONLY") is ConstraintStatus.fails


def test_slow_run_fails_the_time() -> None:
    """A run that takes 100 s fails the paper's 72 s."""
    assert _status(check_run(_episode(0.05, 100.0, paper.FINAL_POSE), PAPER), "RUN-TIME") is ConstraintStatus.fails
