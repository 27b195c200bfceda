"""The closed loop compiled to fast code, for campaigns of many episodes.

``run_episode`` is a drop-in for ``nav_impl.sim.episode.run_episode`` (same signature, the same
``Episode`` bit for bit); ``run_batch`` runs many episodes in one call and returns their key
numbers (``BatchResult``). numba compiles the loop when it is installed (``nav_impl.fast.jit``);
without it (or with ``NAVPROOF_NO_NUMBA`` set) ``run_batch`` runs the numpy lockstep path
(``nav_impl.fast.vector``) and ``run_episode`` the reference simulator.
"""

from __future__ import annotations

from collections.abc import Sequence

from nav_impl.controller import Controller
from nav_impl.fast import jit, loop, vector
from nav_impl.fast.loop import BatchResult
from nav_impl.sim import episode as reference
from nav_impl.sim.deadlock import Limits
from nav_impl.sim.episode import Episode
from nav_impl.sim.kinematics import Pose
from nav_impl.sim.sonar import SonarModel
from nav_impl.sim.world import World


def run_episode(
    controller: Controller,
    world: World,
    start: Pose,
    goal_xy: Sequence[float],
    sonar: SonarModel,
    *,
    seed: int = 0,
    limits: Limits | None = None,
) -> Episode:
    """One episode through the compiled loop (the reference simulator without numba): the Episode
    ``nav_impl.sim.episode.run_episode`` returns, bit for bit."""
    run = loop.run_episode if jit.AVAILABLE else reference.run_episode
    return run(controller, world, start, goal_xy, sonar, seed=seed, limits=limits)


def run_batch(
    controller: Controller,
    worlds: Sequence[World],
    starts: Sequence[Pose],
    goals: Sequence[Sequence[float]],
    sonar: SonarModel,
    *,
    seeds: Sequence[int] | None = None,
    limits: Limits | None = None,
) -> BatchResult:
    """Episodes e = 0.. (``worlds[e]``, ``starts[e]``, ``goals[e]``, ``seeds[e]``) in one call: numba's
    loop, or numpy's lockstep path without numba; row e equals ``run_episode``'s key numbers."""
    run = loop.run_batch if jit.AVAILABLE else vector.run_batch
    return run(controller, worlds, starts, goals, sonar, seeds=seeds, limits=limits)


__all__ = ["BatchResult", "run_batch", "run_episode"]
