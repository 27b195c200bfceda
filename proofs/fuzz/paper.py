"""The paper's experiment (Section 4) in the reconstructed world, with its numbers beside ours."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from nav_impl.sim.episode import Episode
from nav_impl.sim.scenario import Scenario, shipped_scenario
from nav_impl.sim.sonar import echo_points
from nav_impl.sim.world import Circle, Polygon, Segment
from proofs.obligation import Outcome
from proofs.records import Obstacle, Series, SimDetails, SimWitness
from proofs.results import Verdict
from spec.configs import CONFIGS, Config

#: What Section 4 reports: "This experiment took 72 s" and the pose at the goal point.
PAPER_TIME_S = 72.0
PAPER_FINAL_POSE = (5.466, 3.496, 3.066)
PAPER_TARGET = (5.5, 3.5)

STATEMENT = (
    "In the reconstructed Section 4 world the robot reaches the target (5.5, 3.5) from (0, 0, 0) without "
    "collision or deadlock, as the paper's robot did in 72 s."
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


def experiment_details(scenario: Scenario, episode: Episode, max_points: int = 300) -> SimDetails:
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
    )


def _floats(xs: Sequence[float | str]) -> tuple[float, ...]:
    return tuple(float(v) for v in xs)


def _obstacle(o: Circle | Segment | Polygon) -> Obstacle:
    if isinstance(o, Circle):
        return Obstacle("circle", ((o.x_m, o.y_m),), o.radius_m)
    if isinstance(o, Segment):
        return Obstacle("segment", ((o.ax_m, o.ay_m), (o.bx_m, o.by_m)))
    return Obstacle("polygon", tuple((float(a), float(b)) for a, b in o.vertices_m))


def run_paper_experiment(config: Config, sensor: str = "ray") -> Outcome:
    """Run the experiment; refuted (with the outcome as witness) unless the robot reaches the target."""
    sc = paper_scenario(config, sensor)
    ep = sc.run()
    details = experiment_details(sc, ep)
    x, y, th = ep.final_pose
    summary = (
        f"{ep.outcome} at t = {ep.time_s:.1f} s, final pose ({x:.3f}, {y:.3f}, {th:.3f}); "
        f"paper: reached in {PAPER_TIME_S:g} s at {PAPER_FINAL_POSE}"
    )
    if ep.outcome == "reached":
        return Outcome(Verdict.not_refuted, message=summary + " (one run, not a proof)", details=details)
    witness = SimWitness(
        scenario="paper.json",
        outcome=ep.outcome,
        time_s=round(ep.time_s, 3),
        final_pose=(round(x, 4), round(y, 4), round(th, 4)),
        reason=ep.reason,
    )
    return Outcome(Verdict.refuted, witness=witness, message=summary, details=details)
