"""Robustness values and the cross-entropy optimiser that minimises them."""

from __future__ import annotations

import statistics
from dataclasses import replace

import numpy as np

from nav_impl.controller import Controller
from nav_impl.sim.collision import Footprint
from nav_impl.sim.contact import contact_sector
from nav_impl.sim.deadlock import ticks
from nav_impl.sim.episode import Episode, run_episode
from nav_impl.sim.reachability import reachable
from nav_impl.sim.sonar import sonar_model
from nav_impl.sim.world import Circle, World
from proofs.fuzz.campaign import FUZZ_LIMITS
from proofs.fuzz.optimise import Box, cma_es, cross_entropy, uniform_search
from proofs.fuzz.planted import PLANTED, PLANTED_LIMITS, REACH_TOL_M, Planted, Region, Runner, Task, reach_shortfall
from proofs.fuzz.robustness import (
    FAR_M,
    clearance_robustness,
    collision_robustness,
    contact_robustness,
    deadlock_margin,
    deadlock_robustness,
    goal_progress,
)
from spec.configs import CONFIGS
from spec.derived import zone_m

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
    assert deadlock_robustness(ep, (3.0, 0.0), FUZZ_LIMITS, CFG.params.period_s) > 1.4


def test_cross_entropy_needs_fewer_evaluations_than_uniform_on_a_narrow_well() -> None:
    """On a 3-D box whose failures fill a small ball, the optimiser's median evaluations are below uniform search's."""
    box = Box(("a", "b", "c"), (0.0, 0.0, 0.0), (1.0, 1.0, 1.0))
    centre = np.array([0.8, 0.2, 0.65])

    def robustness(x: np.ndarray) -> float:
        return float(np.linalg.norm(x - centre)) - 0.05

    cem = [cross_entropy(robustness, box, np.random.default_rng(s), 400).evaluations for s in range(10)]
    uni = [uniform_search(robustness, box, np.random.default_rng(s), 400).evaluations for s in range(10)]
    assert statistics.median(cem) < statistics.median(uni)


def _samples(name: str, n: int, seed: int) -> list[tuple[Planted, Task, Episode]]:
    """Episodes of ``n`` uniform points of the planted class called ``name`` (valid tasks only)."""
    [planted] = [p for p in PLANTED if p.name == name]
    runner = Runner(planted, CFG, "ray")
    out = []
    for x in planted.box.uniform(np.random.default_rng(seed), n):
        task, ep = runner.episode(x)
        if ep is not None:
            out.append((planted, task, ep))
    return out


def test_clearance_robustness_is_at_most_zero_exactly_at_contact() -> None:
    """Over a pole hit, an empty world and drawn pole worlds, the clearance robustness is <= 0 iff the episode collided."""
    episodes = [_run(World((Circle(1.0, 0.0, 0.01),))), _run(World(()))] + [
        ep for _, _, ep in _samples("pole between beams", 40, 3)
    ]
    assert any(ep.outcome == "collision" for ep in episodes) and any(ep.outcome != "collision" for ep in episodes)
    for ep in episodes:
        assert (clearance_robustness(ep, CFG.params.range_max_m) <= 0.0) == (ep.outcome == "collision"), ep.reason


def test_clearance_robustness_prefers_a_close_call_the_sonar_did_not_see() -> None:
    """Passing a thin pole unseen in a blind gap scores lower than passing a wall at the same clearance that every scan sees."""
    ep = _run(World(()))
    c = np.full(len(ep.clearance_m), 0.3)
    blind = replace(ep, clearance_m=c, readings=np.full_like(ep.readings, CFG.params.range_max_m))
    seen = replace(ep, clearance_m=c, readings=np.full_like(ep.readings, 0.3))
    assert clearance_robustness(blind, CFG.params.range_max_m) < clearance_robustness(seen, CFG.params.range_max_m) == 0.3


def test_deadlock_margin_is_zero_exactly_when_a_deadlock_rule_fired() -> None:
    """Over drawn U-trap worlds, the deadlock margin is 0 iff the episode ended in a deadlock, and in [0, 1]."""
    samples = _samples("U-trap", 40, 5)
    assert {ep.outcome for _, _, ep in samples} >= {"deadlock", "reached"}
    for _, task, ep in samples:
        m = deadlock_margin(ep, task.goal, PLANTED_LIMITS, CFG.params.period_s)
        assert 0.0 <= m <= 1.0 and (m == 0.0) == (ep.outcome == "deadlock"), ep.reason


def test_pause_margin_is_zero_exactly_at_a_stall_in_pause() -> None:
    """Over drawn passage worlds, the Pause-stall margin is 0 iff the stall rule ended it, every stalled tick in Pause."""
    samples = _samples("Pause trap", 40, 7)
    last = ticks(PLANTED_LIMITS.stall_s, CFG.params.period_s)
    stalls = [ep.reason.startswith("stall") and set(ep.states[-last:]) == {"Pause"} for _, _, ep in samples]
    assert any(stalls) and not all(stalls)
    for (_, task, ep), stall in zip(samples, stalls):
        margin = deadlock_margin(ep, task.goal, PLANTED_LIMITS, CFG.params.period_s, stall_state="Pause")
        assert (margin == 0.0) == stall, ep.reason


def test_trap_robustness_is_at_most_zero_exactly_when_trapped_inside() -> None:
    """Over drawn U-trap worlds and a found one, robustness <= 0 iff a deadlock fired in the U, goal behind, world feasible."""
    [planted] = [p for p in PLANTED if p.name == "U-trap"]
    runner = Runner(planted, CFG, "ray")
    found = cross_entropy(runner.robustness, planted.box, np.random.default_rng(6), 60)
    task, ep = runner.episode(np.array(found.best_point))
    assert found.first_failure is not None and ep is not None
    samples = [(planted, task, ep), *_samples("U-trap", 60, 11)]
    verdicts = []
    for planted, task, ep in samples:
        assert task.region is not None
        # The pose whose scan issued the last command: where the robot stood when the rule fired.
        inside = task.region.distance(*ep.poses[len(ep.commands) - 1, :2]) == 0.0
        behind = task.unmet_m == 0.0
        feasible = reachable(task.world, task.start[:2], task.goal, zone_m(CFG.params))
        trapped = ep.outcome == "deadlock" and inside and behind and feasible
        assert (planted.robustness(task, ep, CFG, runner.sonar) <= 0.0) == trapped, ep.reason
        verdicts.append(trapped)
    assert verdicts[0] and not all(verdicts)


def test_pause_trap_robustness_is_at_most_zero_exactly_at_a_stall_in_pause_inside() -> None:
    """Over drawn passage worlds and a found one, robustness <= 0 iff it stalled in Pause inside, route through, feasible."""
    [planted] = [p for p in PLANTED if p.name == "Pause trap"]
    runner = Runner(planted, CFG, "ray")
    found = cross_entropy(runner.robustness, planted.box, np.random.default_rng(0), 400)
    hit, hit_ep = runner.episode(np.array(found.best_point))
    assert found.first_failure is not None and hit_ep is not None
    last = ticks(PLANTED_LIMITS.stall_s, CFG.params.period_s)
    verdicts = []
    for task, ep in [(hit, hit_ep), *((t, e) for _, t, e in _samples("Pause trap", 60, 13))]:
        assert task.region is not None
        stalled = ep.reason.startswith("stall") and set(ep.states[-last:]) == {"Pause"}
        inside = task.region.distance(*ep.poses[len(ep.commands) - 1, :2]) == 0.0
        feasible = reachable(task.world, task.start[:2], task.goal, zone_m(CFG.params))
        trapped = stalled and inside and task.unmet_m == 0.0 and feasible
        assert (planted.robustness(task, ep, CFG, runner.sonar) <= 0.0) == trapped, ep.reason
        verdicts.append(trapped)
    assert verdicts[0] and not all(verdicts)


def test_pole_robustness_is_at_most_zero_exactly_at_a_touch_between_beams() -> None:
    """Over drawn pole worlds and a found one, the class robustness is <= 0 iff the pole was touched at a point in a gap."""
    [planted] = [p for p in PLANTED if p.name == "pole between beams"]
    runner = Runner(planted, CFG, "ray")
    found = cross_entropy(runner.robustness, planted.box, np.random.default_rng(3), 200)
    hit_task, hit = runner.episode(np.array(found.best_point))
    assert found.first_failure is not None and hit is not None
    fp = Footprint.of(CFG.params)
    verdicts = []
    for _, task, ep in [(planted, hit_task, hit), *_samples("pole between beams", 60, 13)]:
        gap = ep.contact is not None and contact_sector(
            task.world.obstacles[ep.contact.obstacle], fp, ep, CFG.params, runner.sonar.aperture_rad
        ).startswith("gap")
        assert (planted.robustness(task, ep, CFG, runner.sonar) <= 0.0) == gap, ep.reason
        verdicts.append(gap)
    assert verdicts[0] and not all(verdicts)


def test_region_distance_is_zero_inside_and_euclidean_outside() -> None:
    """A turned rectangle's distance is 0 inside it and the distance to its nearest corner beyond a corner."""
    r = Region(1.0, 2.0, np.pi / 2, 0.5, 0.25)
    assert r.distance(1.2, 2.4) == 0.0
    assert abs(r.distance(1.0 + 0.25 + 0.3, 2.0 + 0.5 + 0.4) - 0.5) < 1e-12


def test_cross_entropy_finds_a_planted_wall_end_collision_in_a_small_budget() -> None:
    """At seed 0 the restarted cross-entropy search finds a wall end touched at a front corner within 300 episodes."""
    [planted] = [p for p in PLANTED if p.name == "wall end at a front corner"]
    runner = Runner(planted, CFG, "ray")
    found = cross_entropy(runner.robustness, planted.box, np.random.default_rng(0), 300)
    assert found.first_failure is not None and found.best_robustness <= 0.0
    task, ep = runner.episode(np.array(found.best_point))
    assert ep is not None and ep.outcome == "collision" and planted.robustness(task, ep, CFG, runner.sonar) <= 0.0


def test_cross_entropy_restarts_out_of_a_basin_without_a_failure() -> None:
    """On a box with a wide shallow basin and a narrow failing well far from it, restarts find the well that one start misses."""
    box = Box(("a", "b"), (0.0, 0.0), (1.0, 1.0))

    def robustness(x: np.ndarray) -> float:
        shallow = 0.2 + float(np.linalg.norm(x - 0.3))
        return min(shallow, float(np.linalg.norm(x - 0.9)) * 10 - 0.6)

    once = [cross_entropy(robustness, box, np.random.default_rng(s), 400, patience=10**6) for s in range(10)]
    restarted = [cross_entropy(robustness, box, np.random.default_rng(s), 400) for s in range(10)]
    assert sum(s.first_failure is not None for s in restarted) > sum(s.first_failure is not None for s in once)


def test_cma_es_needs_fewer_evaluations_than_uniform_in_a_thin_diagonal_valley() -> None:
    """Where the failures fill a thin band across two parameters, CMA-ES's median evaluations are below uniform search's."""
    box = Box(("a", "b", "c"), (0.0, 0.0, 0.0), (1.0, 1.0, 1.0))

    def robustness(x: np.ndarray) -> float:
        return 5.0 * abs(float(x[0] - x[1])) + abs(float(x[0] + x[1]) - 1.6) + abs(float(x[2]) - 0.3) - 0.05

    cma = [cma_es(robustness, box, np.random.default_rng(s), 600) for s in range(10)]
    uni = [uniform_search(robustness, box, np.random.default_rng(s), 600) for s in range(10)]
    assert all(s.first_failure is not None for s in cma)
    assert statistics.median(s.evaluations for s in cma) < statistics.median(s.evaluations for s in uni)


def test_cma_es_stops_at_its_first_failing_point() -> None:
    """CMA-ES reports the evaluation at which robustness first reached 0, and that point's value."""
    box = Box(("a", "b"), (0.0, 0.0), (1.0, 1.0))
    seen: list[float] = []

    def robustness(x: np.ndarray) -> float:
        seen.append(float(np.linalg.norm(x - 0.7)) - 0.03)
        return seen[-1]

    found = cma_es(robustness, box, np.random.default_rng(4), 500)
    assert found.first_failure == len(seen) and seen[-1] <= 0.0 and min(seen[:-1]) > 0.0
    assert found.best_robustness == seen[-1]


def test_contact_robustness_is_at_most_zero_exactly_at_contact() -> None:
    """Over a pole hit, an empty world and drawn pole worlds, the contact robustness is <= 0 iff the episode collided."""
    episodes = [_run(World((Circle(1.0, 0.0, 0.01),))), _run(World(()))] + [
        ep for _, _, ep in _samples("pole between beams", 40, 17)
    ]
    assert any(ep.outcome == "collision" for ep in episodes) and any(ep.outcome != "collision" for ep in episodes)
    for ep in episodes:
        assert (contact_robustness(ep, CFG.params.range_max_m) <= 0.0) == (ep.outcome == "collision"), ep.reason


def test_contact_robustness_is_lower_for_a_faster_approach_at_the_same_clearance() -> None:
    """Two scans at the same clearance score lower when the robot drives toward it faster (a shorter time to contact)."""
    ep = _run(World(()))
    c = np.full(len(ep.clearance_m), 0.05)
    slow = replace(ep, clearance_m=c, commands=np.column_stack([np.full(len(ep.commands), 0.02), ep.commands[:, 1]]))
    fast = replace(ep, clearance_m=c, commands=np.column_stack([np.full(len(ep.commands), 0.3), ep.commands[:, 1]]))
    assert contact_robustness(fast, CFG.params.range_max_m) < contact_robustness(slow, CFG.params.range_max_m)


def test_deadlock_robustness_is_zero_exactly_at_a_deadlock() -> None:
    """Over drawn U-trap worlds, the deadlock robustness is 0 iff the episode ended in a deadlock, and never negative."""
    samples = _samples("U-trap", 40, 19)
    assert {ep.outcome for _, _, ep in samples} >= {"deadlock", "reached"}
    for _, task, ep in samples:
        value = deadlock_robustness(ep, task.goal, PLANTED_LIMITS, CFG.params.period_s)
        assert value >= 0.0 and (value == 0.0) == (ep.outcome == "deadlock"), ep.reason


def test_reach_shortfall_is_zero_exactly_when_a_zone_disk_reaches_the_goal() -> None:
    """Over drawn passage tasks, the shortfall is 0 iff a disk of R + D_s reaches the goal; else a disk that much smaller does."""
    [planted] = [p for p in PLANTED if p.name == "Pause trap"]
    zone = zone_m(CFG.params)
    shortfalls = []
    for x in planted.box.uniform(np.random.default_rng(23), 30):
        task = planted.task(x)
        short = reach_shortfall(task, zone)
        start = (task.start[0], task.start[1])
        assert 0.0 <= short <= zone and (short == 0.0) == reachable(task.world, start, task.goal, zone)
        if short > 0.0:
            assert reachable(task.world, start, task.goal, zone - short)
            assert not reachable(task.world, start, task.goal, zone - short + REACH_TOL_M)
        shortfalls.append(short)
    assert any(s == 0.0 for s in shortfalls) and any(s > 0.0 for s in shortfalls)
