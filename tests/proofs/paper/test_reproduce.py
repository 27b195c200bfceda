"""The reproduction: Wilson intervals, the injected simulator, and stop classes from a run's record."""

from __future__ import annotations

from collections.abc import Sequence

import pytest

from nav_impl.controller import Controller
from nav_impl.sim.deadlock import Limits
from nav_impl.sim.episode import Episode, run_episode
from nav_impl.sim.kinematics import Pose
from nav_impl.sim.sonar import SonarModel
from nav_impl.sim.world import World
from proofs.fuzz.paper import world_named
from proofs.paper.reproduce import run_reading, wilson
from proofs.paper.stops import stop_class
from proofs.paper.worlds import paper_worlds
from spec.configs import CONFIGS
from spec.paper import V_MAX_READINGS


def test_wilson_interval_of_no_success() -> None:
    """0 of 200 has the 95 % Wilson interval [0, 1.88 %]."""
    low, high = wilson(0, 200)
    assert low == 0.0 and high == pytest.approx(0.01884, abs=1e-4)


def test_wilson_interval_of_all_successes() -> None:
    """10 of 10 has a lower bound of about 72.2 %."""
    assert wilson(10, 10)[0] == pytest.approx(0.7225, abs=1e-3)


def test_runner_is_injected() -> None:
    """run_reading runs every world and its passage leg through the callable it is given, not the reference simulator."""
    calls: list[int] = []

    def runner(
        controller: Controller,
        world: World,
        start: Pose,
        goal_xy: Sequence[float],
        sonar: SonarModel,
        *,
        seed: int = 0,
        limits: Limits | None = None,
    ) -> Episode:
        calls.append(1)
        return run_episode(controller, world, start, goal_xy, sonar, seed=seed, limits=Limits(time_limit_s=0.2))

    summary, _ = run_reading(CONFIGS["corrected"], V_MAX_READINGS[0], [world_named("paper-s0-w000")], runner=runner)
    assert calls == [1, 1] and summary.world_stops == ("timeout: no outcome within 0.2 s (Forward)",)


def test_printed_flip_flops_in_option_1() -> None:
    """In the first generated world, printed at 0.3 m/s stops flipping TurnLeft/TurnRight in Option 1."""
    cfg = CONFIGS["printed"]
    sc = world_named("paper-s0-w000").scenario
    ctl = Controller(cfg.variant, cfg.params, law=cfg.law, policy_name=cfg.policy)
    ep = run_episode(ctl, sc.world, sc.start, sc.goal, sc.sonar, limits=sc.limits)
    assert stop_class(ep, ctl, sc.goal) == "TurnLeft/TurnRight flip-flop (Option 1)"


def test_stateful_pause_names_the_sonar_inside_the_zone() -> None:
    """In the first generated world, corrected-stateful stops in Pause entered while turning, and the class names
    the side sonar whose echo is inside the zone."""
    cfg = CONFIGS["corrected-stateful"]
    sc = world_named("paper-s0-w000").scenario
    ctl = Controller(cfg.variant, cfg.params, law=cfg.law, policy_name=cfg.policy)
    ep = run_episode(ctl, sc.world, sc.start, sc.goal, sc.sonar, limits=sc.limits)
    assert stop_class(ep, ctl, sc.goal) == "absorbing Pause (entered from TurnLeft; sonar 7 inside the zone)"


@pytest.mark.slow
def test_stateful_dsred_passes_the_passage_legs_the_memoryless_one_passes() -> None:
    """Over 20 generated worlds (ray sonar), corrected-stateful-dsred reaches the target from every passage leg
    corrected-dsred reaches it from: its latch never turns it toward the nearer doorway edge."""
    ws = tuple(paper_worlds(20, 0))
    reading = V_MAX_READINGS[-1]
    memoryless, _ = run_reading(CONFIGS["corrected-dsred"], reading, ws)
    stateful, _ = run_reading(CONFIGS["corrected-stateful-dsred"], reading, ws)
    assert memoryless.leg_runs == stateful.leg_runs == 20 and stateful.leg_reached >= memoryless.leg_reached > 0
