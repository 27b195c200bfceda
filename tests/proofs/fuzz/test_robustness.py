"""Robustness values and the cross-entropy optimiser that minimises them."""

from __future__ import annotations

import statistics

import numpy as np

from nav_impl.controller import Controller
from nav_impl.sim.episode import run_episode
from nav_impl.sim.sonar import sonar_model
from nav_impl.sim.world import Circle, World
from proofs.fuzz.campaign import FUZZ_LIMITS
from proofs.fuzz.optimise import Box, cross_entropy, uniform_search
from proofs.fuzz.robustness import FAR_M, collision_robustness, deadlock_robustness, goal_progress
from spec.configs import CONFIGS

CFG = CONFIGS["corrected"]
CONTROLLER = Controller(CFG.variant, CFG.params, law=CFG.law, policy_name=CFG.policy)


def _run(world: World, goal: tuple[float, float] = (3.0, 0.0)):  # type: ignore[no-untyped-def]
    return run_episode(CONTROLLER, world, (0.0, 0.0, 0.0), goal, sonar_model("ray"), limits=FUZZ_LIMITS)


def test_collision_robustness_is_at_most_zero_exactly_at_contact() -> None:
    """A thin pole dead ahead between beams is hit (robustness <= 0); an empty world stays far (robustness > 0)."""
    hit = _run(World((Circle(1.0, 0.0, 0.01),)))
    free = _run(World(()))
    assert hit.outcome == "collision" and collision_robustness(hit) <= 0.0
    assert free.outcome == "reached" and collision_robustness(free) > FAR_M - 1.0


def test_goal_progress_and_deadlock_robustness_of_a_reached_goal() -> None:
    """Reaching the goal is full progress and the highest deadlock robustness (no stagnation)."""
    ep = _run(World(()))
    assert goal_progress(ep, (3.0, 0.0)) > 0.95
    assert deadlock_robustness(ep, (3.0, 0.0), FUZZ_LIMITS.progress_window_s) > 1.4


def test_cross_entropy_needs_fewer_evaluations_than_uniform_on_a_narrow_well() -> None:
    """On a 3-D box whose failures fill a small ball, the optimiser's median evaluations are below uniform search's."""
    box = Box(("a", "b", "c"), (0.0, 0.0, 0.0), (1.0, 1.0, 1.0))
    centre = np.array([0.8, 0.2, 0.65])

    def robustness(x: np.ndarray) -> float:
        return float(np.linalg.norm(x - centre)) - 0.05

    cem = [cross_entropy(robustness, box, np.random.default_rng(s), 400).evaluations for s in range(10)]
    uni = [uniform_search(robustness, box, np.random.default_rng(s), 400).evaluations for s in range(10)]
    assert statistics.median(cem) < statistics.median(uni)
