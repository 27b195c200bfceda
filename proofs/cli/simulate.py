"""``navproof simulate paper|FILE``: run one episode and report it beside the paper's numbers.

Exit code 0 when the episode ran (whatever its outcome: this is a tool, not a verdict), 2 for a
bad scenario file or argument.
"""

from __future__ import annotations

import argparse
import json
from typing import Any

from nav_impl.sim.episode import Episode
from nav_impl.sim.scenario import Scenario, load_scenario
from nav_impl.sim.sonar import SONAR_MODELS
from proofs.fuzz.figure import episode_figure
from proofs.fuzz.paper import PAPER_FINAL_POSE, PAPER_TIME_S, comparison, paper_scenario
from proofs.render.atomic import write_text_atomic
from proofs.results import _jsonable
from spec.configs import CONFIGS


def register(sub: argparse._SubParsersAction) -> None:
    """Add the subcommand."""
    p = sub.add_parser(
        "simulate",
        help="run the paper's experiment or a scenario file",
        description="Run one closed-loop episode: 'paper' (the reconstructed Section 4 world) or a "
        "scenario FILE, and report outcome, time, final pose and minimum clearance.",
    )
    p.add_argument("scenario", metavar="paper|FILE")
    p.add_argument(
        "--variant", choices=list(CONFIGS), help="configuration to run (paper default: corrected; FILE default: the file's)"
    )
    p.add_argument("--sensor", choices=list(SONAR_MODELS), help="sonar model (default: ray / the file's)")
    p.add_argument("--plot", metavar="FILE", help="write the path, sonar points, heading, v and omega as SVG")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def episode_json(episode: Episode) -> dict[str, Any]:
    """The documented JSON object of an episode: outcome, time_s, final_pose, min_clearance_m, ..."""
    return _jsonable(episode.summary())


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


def run(args: argparse.Namespace) -> int:
    """Execute ``simulate``."""
    paper = args.scenario == "paper"
    if paper:
        sc = paper_scenario(CONFIGS[args.variant or "corrected"], args.sensor or "ray")
    else:
        sc = load_scenario(args.scenario, variant=args.variant, sensor=args.sensor)
    ep = sc.run()
    if args.plot:
        write_text_atomic(args.plot, episode_figure(sc, ep))
    if args.json:
        out = episode_json(ep)
        if paper:
            out["paper"] = _jsonable(comparison(ep))
        print(json.dumps(out, allow_nan=False))
    else:
        print("\n".join(episode_text(sc, ep, paper)))
        if args.plot:
            print(f"plot          {args.plot}")
    return 0
