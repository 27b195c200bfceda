"""``navproof simulate paper|FILE``: run one episode and report it beside the paper's numbers.

Exit code 0 when the episode ran (whatever its outcome: this is a tool, not a verdict), 2 for a
bad scenario file or argument.
"""

from __future__ import annotations

import argparse
import json

from proofs.cli.args import DeferredChoices, add_variant_or_controller, sonar_models
from spec.configs import CONFIGS


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the subcommand."""
    p = sub.add_parser(
        "simulate",
        help="run the paper's experiment or a scenario file",
        description="Run one closed-loop episode: 'paper' (the reconstructed Section 4 world) or a "
        "scenario FILE, and report outcome, time, final pose and minimum clearance.",
    )
    p.add_argument("scenario", metavar="paper|FILE")
    add_variant_or_controller(
        p, choices=list(CONFIGS), help="configuration to run (paper default: corrected; FILE default: the file's)"
    )
    p.add_argument(
        "--sensor",
        choices=DeferredChoices(sonar_models),
        metavar="MODEL",
        help="sonar model: %(choices)s (default: ray / the file's)",
    )
    p.add_argument("--plot", metavar="FILE", help="write the path, sonar points, heading, v and omega as SVG")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Execute ``simulate``."""
    from nav_impl.sim.scenario import load_scenario
    from proofs.cli.paths import output_file
    from proofs.fuzz.figure import episode_figure
    from proofs.fuzz.paper import comparison, paper_scenario
    from proofs.render.atomic import write_text_atomic
    from proofs.render.episode import episode_json, episode_text

    if args.plot is not None:
        output_file(args.plot, "plot")
    from proofs.results import _jsonable
    from proofs.run.selection import select_controller

    user = select_controller(args.controller, None)[0].config if args.controller else None
    paper = args.scenario == "paper"
    if paper:
        sc = paper_scenario(user or CONFIGS[args.variant or "corrected"], args.sensor or "ray")
    else:
        sc = load_scenario(args.scenario, variant=user.name if user else args.variant, sensor=args.sensor)
    ep = sc.run()
    if args.plot is not None:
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
