"""The paper's experiment (Section 4) as a distribution over generated worlds that satisfy its
constraints (proofs.paper), with its numbers beside ours.

``SIM-PAPER-EXPERIMENT`` runs a configuration at every v_max reading (spec.paper.V_MAX_READINGS)
over ``worlds`` worlds of the seeded sampler; the details plot the best-matching world's run and
carry the whole distribution. The simulator is injected (``runner``), the reference
``nav_impl.sim.episode.run_episode`` by default.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from functools import lru_cache
from typing import Any

import numpy as np

from nav_impl.fast import run_episode
from nav_impl.sim.episode import Episode
from nav_impl.sim.scenario import Scenario, shipped_scenario
from nav_impl.sim.sonar import echo_points, sonar_model
from nav_impl.sim.world import Circle, Polygon, Segment
from proofs.obligation import Outcome
from proofs.paper.check import check_run, check_world
from proofs.paper.reproduce import Runner, WorldRun, run_reading
from proofs.paper.worlds import GENERATOR, PaperWorld, paper_worlds
from proofs.records import Obstacle, Reproduction, Series, SimDetails, SimWitness
from proofs.results import Verdict
from spec import paper
from spec.configs import CONFIGS, Config
from spec.params import PAPER

#: What Section 4 reports: "This experiment took 72 s" and the pose at the goal point.
PAPER_TIME_S = paper.TIME_S
PAPER_FINAL_POSE = paper.FINAL_POSE
PAPER_TARGET = paper.TARGET

#: Worlds per configuration: ``check --fast`` (sized for the CI budget with the reference
#: simulator: 3 readings x 4 worlds is 12 episodes per configuration) and ``check``.
FAST_WORLDS = 4
THOROUGH_WORLDS = 200

STATEMENT = (
    "Over generated worlds that satisfy Section 4's constraints (spec.paper), the robot reaches the target "
    "(5.5, 3.5) from (0, 0, 0) without collision or deadlock at every v_max reading, as the paper's robot did in 72 s."
)


@lru_cache(maxsize=4)
def _worlds(count: int, seed: int) -> tuple[PaperWorld, ...]:
    return tuple(paper_worlds(count, seed))


def world_named(name: str) -> PaperWorld:
    """A generated world by its name (``paper-s<seed>-w<index>``): the sampler is deterministic."""
    seed, index = (int(part[1:]) for part in name.removeprefix("paper-").split("-"))
    return _worlds(index + 1, seed)[index]


def _under(sc: Scenario, config: Config, v_max_mps: float) -> Scenario:
    return Scenario(
        sc.world,
        sc.start,
        sc.goal,
        config.variant,
        config.law,
        config.policy,
        config.params.replace(v_max_mps=v_max_mps),
        sc.sonar,
        sc.seed,
        sc.limits,
        sc.name,
        sc.notes,
    )


def best_scenario(config: Config, details: SimDetails) -> Scenario:
    """The scenario whose run ``details`` plots: the best-matching generated world under ``config``
    at the reading it ran (the shipped world when there is no distribution)."""
    rep = details.reproduction
    if rep is None:
        return paper_scenario(config, details.sensor)
    [reading] = [r for r in paper.V_MAX_READINGS if r.name == rep.best_reading]
    sc = world_named(rep.best_world).scenario
    sc = _under(sc, config, reading.v_max_mps)
    return Scenario(
        sc.world,
        sc.start,
        sc.goal,
        sc.variant,
        sc.law,
        sc.policy,
        sc.params,
        sonar_model(details.sensor),
        sc.seed,
        sc.limits,
        sc.name,
        sc.notes,
    )


def paper_scenario(config: Config, sensor: str = "ray") -> Scenario:
    """The shipped paper world under ``config`` (its variant, law, policy and parameters)."""
    # A user's controller is no scenario-file variant: its world is read as written, then run under config.
    sc = shipped_scenario("paper", variant=config.name if config.name in CONFIGS else None, sensor=sensor)
    return Scenario(
        sc.world,
        sc.start,
        sc.goal,
        config.variant,
        config.law,
        config.policy,
        config.params,
        sc.sonar,
        sc.seed,
        sc.limits,
        sc.name,
        sc.notes,
    )


def comparison(episode: Episode) -> dict[str, Any]:
    """Our key numbers beside the paper's."""
    x, y, th = episode.final_pose
    return {
        "time_s": episode.time_s,
        "paper_time_s": PAPER_TIME_S,
        "final_pose": [x, y, th],
        "paper_final_pose": list(PAPER_FINAL_POSE),
        "final_distance_to_target_m": math.hypot(x - PAPER_TARGET[0], y - PAPER_TARGET[1]),
    }


def experiment_details(
    scenario: Scenario, episode: Episode, max_points: int = 300, reproduction: Reproduction | None = None
) -> SimDetails:
    """Details for reports: outcome, numbers beside the paper's, downsampled series for Fig. 7-like
    plots (path, heading, v, omega), sonar points and the world."""
    n = episode.ticks
    every = max(1, int(np.ceil(n / 60)))  # about 60 scans of 8 points each
    pts: Any = echo_points(episode.poses[:n:every], episode.readings[::every], scenario.params).reshape(-1, 2) if n else []
    echoes = tuple((round(float(px), 3), round(float(py), 3)) for px, py in pts if np.isfinite(px))
    x, y, th = (float(v) for v in episode.final_pose)
    s = episode.series(max_points)
    series = Series(
        t_s=_floats(s["t"]),
        x_m=_floats(s["x"]),
        y_m=_floats(s["y"]),
        heading_rad=_floats(s["heading"]),
        v_mps=_floats(s["v"]),
        omega_radps=_floats(s["omega"]),
        state=tuple(str(v) for v in s["state"]),
    )
    sx, sy, sth = (float(v) for v in scenario.start)
    gx, gy = (float(v) for v in scenario.goal)
    return SimDetails(
        outcome=episode.outcome,
        reason=episode.reason,
        time_s=float(episode.time_s),
        paper_time_s=PAPER_TIME_S,
        final_pose=(x, y, th),
        paper_final_pose=PAPER_FINAL_POSE,
        final_distance_to_target_m=math.hypot(x - PAPER_TARGET[0], y - PAPER_TARGET[1]),
        min_clearance_m=float(episode.min_clearance_m),
        ticks=n,
        sensor=scenario.sonar.name,
        variant=scenario.variant,
        law=scenario.law,
        policy=scenario.policy,
        series=series,
        sonar_points_m=echoes,
        world=tuple(_obstacle(o) for o in scenario.world.obstacles),
        start=(sx, sy, sth),
        goal=(gx, gy),
        digest=episode.digest(),
        reproduction=reproduction,
    )


def _floats(xs: Sequence[float | str]) -> tuple[float, ...]:
    return tuple(float(v) for v in xs)


def _obstacle(o: Circle | Segment | Polygon) -> Obstacle:
    if isinstance(o, Circle):
        return Obstacle("circle", ((o.x_m, o.y_m),), o.radius_m)
    if isinstance(o, Segment):
        return Obstacle("segment", ((o.ax_m, o.ay_m), (o.bx_m, o.by_m)))
    return Obstacle("polygon", tuple((float(a), float(b)) for a, b in o.vertices_m))


def run_paper_experiment(
    config: Config, sensor: str = "ray", *, worlds: int = FAST_WORLDS, seed: int = 0, runner: Runner = run_episode
) -> Outcome:
    """The distribution for ``config``; refuted (with the first failing run at the configuration's own
    parameters as witness) unless every run at every reading reaches the target."""
    ws = _worlds(worlds, seed)
    summaries, runs = [], []
    for reading in paper.V_MAX_READINGS:
        reading_run, rr = run_reading(config, reading, ws, sensor=sensor, runner=runner)
        summaries.append(reading_run)
        runs.append((reading, rr))
    best_reading, best = min(((rd, r) for rd, rr in runs for r in rr), key=lambda t: t[1].mismatch)
    sc = _under(best.world.scenario, config, best_reading.v_max_mps)
    shipped = shipped_scenario("paper")
    drawn = max(w.draw for w in ws)
    rep = Reproduction(
        generator=GENERATOR,
        seed=seed,
        worlds=len(ws),
        drawn=drawn,
        readings=tuple(summaries),
        best_world=best.world.scenario.name,
        best_reading=best_reading.name,
        best_world_checks=best.world.checks,
        best_run_checks=check_run(best.episode, best.controller.params),
        shipped_world="paper.json",
        shipped_world_checks=check_world(shipped, PAPER),
    )
    details = experiment_details(sc, best.episode, reproduction=rep)
    rates = "; ".join(f"{s.v_max_mps:g} m/s: {s.reached}/{s.worlds} reached" for s in summaries)
    summary = (
        f"{len(ws)} constraint-satisfying worlds ({drawn} drawn): {rates}; "
        f"paper: reached in {PAPER_TIME_S:g} s at {PAPER_FINAL_POSE}"
    )
    # The witness is the first failing world at the configuration's own v_max, then at any reading.
    ordered = sorted(((rd.v_max_mps != config.params.v_max_mps, i) for i, (rd, _) in enumerate(runs)))
    failing = [r for _, i in ordered for r in runs[i][1] if r.stop != "reached"]
    if not failing:
        return Outcome(Verdict.not_refuted, message=summary + " (sampled, not a proof)", details=details)
    return Outcome(Verdict.refuted, witness=_witness(failing[0]), message=summary, details=details)


def _witness(run: WorldRun) -> SimWitness:
    ep = run.episode
    x, y, th = ep.final_pose
    return SimWitness(
        scenario=run.world.scenario.name,
        outcome=ep.outcome,
        time_s=round(ep.time_s, 3),
        final_pose=(round(x, 4), round(y, 4), round(th, 4)),
        reason=f"{ep.reason} [{run.stop}]",
    )
