"""The paper's experiment (Section 4) in the reconstructed world, with its numbers beside ours."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from nav_impl.sim.episode import Episode
from nav_impl.sim.scenario import Scenario, shipped_scenario
from nav_impl.sim.sonar import echo_points
from proofs.obligation import Outcome
from proofs.results import Verdict
from spec.configs import Config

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
    sc = shipped_scenario("paper", variant=config.name, sensor=sensor)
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


def experiment_details(scenario: Scenario, episode: Episode, max_points: int = 300) -> dict[str, Any]:
    """JSON-ready details for reports: outcome, numbers beside the paper's, downsampled series for
    Fig. 7-like plots (path, heading, v, omega), sonar points and the world."""
    n = episode.ticks
    every = max(1, int(np.ceil(n / 60)))  # about 60 scans of 8 points each
    pts = echo_points(episode.poses[:n:every], episode.readings[::every], scenario.params).reshape(-1, 2) if n else []
    echoes = [[round(float(px), 3), round(float(py), 3)] for px, py in pts if np.isfinite(px)]
    doc = scenario.to_dict("")
    return {
        "outcome": episode.outcome,
        "reason": episode.reason,
        **comparison(episode),
        "min_clearance_m": episode.min_clearance_m,
        "ticks": n,
        "sensor": scenario.sonar.name,
        "variant": scenario.variant,
        "law": scenario.law,
        "policy": scenario.policy,
        "series": episode.series(max_points),
        "sonar_points": echoes,
        "world": doc["world"],
        "start": list(scenario.start),
        "goal": list(scenario.goal),
        "digest": episode.digest(),
    }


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
    witness = {
        "scenario": "paper.json",
        "outcome": ep.outcome,
        "time_s": round(ep.time_s, 3),
        "final_pose": [round(x, 4), round(y, 4), round(th, 4)],
        "reason": ep.reason,
    }
    return Outcome(Verdict.refuted, witness=witness, message=summary, details=details)
