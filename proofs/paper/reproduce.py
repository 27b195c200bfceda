"""Section 4 reproduced as a distribution: one configuration at each v_max reading over generated
worlds that satisfy the paper's constraints, with the success rate's Wilson interval, times, final
poses and the classified stop reasons, and whether the narrow passage was passed: in the full run
and in the passage leg (proofs.paper.passage), each world started just east of its doorway.

The simulator is one injected callable with ``nav_impl.sim.episode.run_episode``'s signature, so a
faster drop-in (the compiled loop) replaces the reference one without other changes.
"""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Protocol

from nav_impl.controller import Controller
from nav_impl.fast import run_episode
from nav_impl.sim.deadlock import Limits
from nav_impl.sim.episode import Episode
from nav_impl.sim.kinematics import Pose, wrap
from nav_impl.sim.sonar import SonarModel, sonar_model
from nav_impl.sim.world import World
from proofs.paper.passage import LEG_LIMITS, doorway, leg_start
from proofs.paper.stops import REACHED, stop_class
from proofs.paper.worlds import PaperWorld
from proofs.records import ReadingRun, Tally
from spec import paper
from spec.configs import Config
from spec.paper import VMaxReading

#: Two-sided 95 % interval.
CONFIDENCE = 0.95
_Z95 = 1.959963984540054


class Runner(Protocol):
    """What runs one closed-loop episode: ``nav_impl.sim.episode.run_episode``'s signature."""

    def __call__(
        self,
        controller: Controller,
        world: World,
        start: Pose,
        goal_xy: Sequence[float],
        sonar: SonarModel,
        *,
        seed: int = 0,
        limits: Limits | None = None,
    ) -> Episode: ...


def wilson(successes: int, n: int, z: float = _Z95) -> tuple[float, float]:
    """The Wilson score interval of a binomial proportion (0, 1 for no trials)."""
    if n == 0:
        return 0.0, 1.0
    p = successes / n
    den = 1 + z * z / n
    mid = (p + z * z / (2 * n)) / den
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / den
    # The ends are exact where the formula would leave rounding residue (0 of n, n of n).
    return (0.0 if successes == 0 else max(0.0, mid - half)), (1.0 if successes == n else min(1.0, mid + half))


@dataclass(frozen=True)
class WorldRun:
    """One world's episode under one configuration and reading, with its stop class."""

    world: PaperWorld
    controller: Controller
    episode: Episode
    stop: str

    @property
    def mismatch(self) -> float:
        """How far the run is from the paper's: 0 for 72 s at (5.466, 3.496, 3.066), larger when
        further (time in units of 72 s, pose in metres and radians; a failure adds 10)."""
        x, y, th = self.episode.final_pose
        fx, fy, fth = paper.FINAL_POSE
        pose = math.hypot(x - fx, y - fy) + abs(wrap(th - fth))
        time = abs(self.episode.time_s - paper.TIME_S) / paper.TIME_S
        return pose + time + (0.0 if self.stop == REACHED else 10.0)


def run_reading(
    config: Config,
    reading: VMaxReading,
    worlds: Sequence[PaperWorld],
    *,
    sensor: str = "ray",
    runner: Runner = run_episode,
    progress: Callable[[], None] | None = None,
) -> tuple[ReadingRun, tuple[WorldRun, ...]]:
    """``config`` at ``reading``'s v_max over ``worlds``: the summary and every world's run."""
    params = config.params.replace(v_max_mps=reading.v_max_mps)
    controller = Controller(config.variant, params, law=config.law, policy_name=config.policy)
    sonar = sonar_model(sensor)
    runs = []
    for w in worlds:
        sc = w.scenario
        ep = runner(controller, sc.world, sc.start, sc.goal, sonar, seed=sc.seed, limits=sc.limits)
        runs.append(WorldRun(w, controller, ep, stop_class(ep, controller, sc.goal)))
        if progress is not None:
            progress()
    legs = []
    for w in worlds:
        sc = w.scenario
        start = leg_start(sc.world, params)
        if start is not None:
            ep = runner(controller, sc.world, start, sc.goal, sonar, seed=sc.seed, limits=LEG_LIMITS)
            legs.append((doorway(sc.world).entered(ep.poses), stop_class(ep, controller, sc.goal)))
    ok = [r for r in runs if r.stop == REACHED]
    leg_stops = Counter(stop for _, stop in legs if stop != REACHED)
    low, high = wilson(len(ok), len(runs))
    fx, fy, fth = paper.FINAL_POSE
    stops = Counter(r.stop for r in runs if r.stop != REACHED)
    summary = ReadingRun(
        reading=reading.name,
        label=reading.label,
        v_max_mps=reading.v_max_mps,
        paper_reading=reading.paper,
        worlds=len(runs),
        reached=len(ok),
        confidence=CONFIDENCE,
        rate_low=low,
        rate_high=high,
        times_s=tuple(round(r.episode.time_s, 3) for r in ok),
        final_pose_errors_m=tuple(round(math.hypot(r.episode.final_pose[0] - fx, r.episode.final_pose[1] - fy), 4) for r in ok),
        final_heading_errors_rad=tuple(round(abs(wrap(r.episode.final_pose[2] - fth)), 4) for r in ok),
        stops=_tallies(stops),
        world_stops=tuple(r.stop for r in runs),
        entered_pocket=sum(doorway(r.world.scenario.world).entered(r.episode.poses) for r in runs),
        leg_runs=len(legs),
        leg_entered=sum(entered for entered, _ in legs),
        leg_reached=sum(stop == REACHED for _, stop in legs),
        leg_stops=_tallies(leg_stops),
    )
    return summary, tuple(runs)


def _tallies(counts: Counter[str]) -> tuple[Tally, ...]:
    return tuple(Tally(k, v) for k, v in sorted(counts.items(), key=lambda kv: (-kv[1], kv[0])))
