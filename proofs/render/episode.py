"""Renderings of one simulated episode for ``simulate`` and ``replay``: the documented JSON object
and human-readable lines (with the paper's numbers beside ours for the paper's experiment)."""

from __future__ import annotations

from typing import Any

from nav_impl.sim.episode import Episode
from nav_impl.sim.scenario import Scenario
from proofs.fuzz.paper import PAPER_FINAL_POSE, PAPER_TIME_S
from proofs.results import _jsonable


def episode_json(episode: Episode) -> dict[str, Any]:
    """The documented JSON object of an episode: outcome, time_s, final_pose, min_clearance_m, ..."""
    out: dict[str, Any] = _jsonable(episode.summary())
    return out


def episode_text(scenario: Scenario, episode: Episode, paper: bool) -> list[str]:
    """Human-readable lines about an episode (with the paper's numbers beside ours for the paper)."""
    x, y, th = episode.final_pose
    px, py, pth = PAPER_FINAL_POSE
    lines = [
        f"scenario      {scenario.name or '-'}",
        f"config        {scenario.variant} (law {scenario.law}, policy {scenario.policy}), sonar {scenario.sonar.name}",
        f"outcome       {episode.outcome}: {episode.reason}",
        f"time          {episode.time_s:.1f} s" + (f"          paper: {PAPER_TIME_S:g} s" if paper else ""),
        f"final pose    ({x:.3f}, {y:.3f}, {th:.3f})" + (f"   paper: ({px}, {py}, {pth})" if paper else ""),
        f"min clearance {episode.min_clearance_m:.4f} m (footprint to nearest obstacle, at control ticks)",
    ]
    if episode.contact is not None:
        c = episode.contact
        lines.append(f"collision     obstacle {c.obstacle} at t={c.time_s:.4f} s, pose ({c.pose[0]:.4f}, {c.pose[1]:.4f})")
    return lines
