"""``navproof replay FILE``: re-run a saved scenario and check it reproduces what it recorded.

A scenario of a user's controller names its controller file (path and SHA-256), which replay
reloads; ``--controller FILE`` gives the file from elsewhere (its text must hash the same).

Exit code 0 when the run reproduces the file's ``expected`` block (the outcome, and every
recorded number bit for bit via the digest) or the file records nothing; 1 when it does not;
2 for a bad file.
"""

from __future__ import annotations

import argparse
import json


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the subcommand."""
    p = sub.add_parser(
        "replay",
        help="re-run a saved scenario (a counterexample) and check it reproduces",
        description="Re-run a scenario file through the compiled controller and compare with its expected outcome and digest.",
    )
    p.add_argument("file", metavar="FILE")
    p.add_argument("--controller", metavar="FILE", help="the scenario's controller file, if it has moved (same text as recorded)")
    p.add_argument("--plot", metavar="FILE", help="write the path, sonar points, heading, v and omega as SVG")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Execute ``replay``."""
    from nav_impl.sim.scenario import load_scenario
    from navproof.plugins import when_missing
    from proofs.cli.paths import output_file
    from proofs.fuzz.figure import episode_figure
    from proofs.render.atomic import write_text_atomic
    from proofs.render.episode import episode_json, episode_text

    if args.plot is not None:
        output_file(args.plot, "plot")

    if args.controller:
        from proofs.run.selection import select_controller

        select_controller(args.controller, None)  # registered before the scenario names it
    sc = when_missing(lambda: load_scenario(args.file))  # it may name a plugin's sonar preset or law
    ep = sc.run()
    exp = sc.expected
    same_outcome = None if exp is None else ep.outcome == exp.outcome
    bit_for_bit = None if exp is None or not exp.digest else ep.digest() == exp.digest
    if args.plot is not None:
        write_text_atomic(args.plot, episode_figure(sc, ep))
    if args.json:
        out = episode_json(ep)
        out["expected"] = (
            None
            if exp is None
            else {"outcome": exp.outcome, "time_s": exp.time_s, "final_pose": list(exp.final_pose), "digest": exp.digest}
        )
        out["reproduced"] = same_outcome
        out["bit_for_bit"] = bit_for_bit
        print(json.dumps(out, allow_nan=False))
    else:
        lines = episode_text(sc, ep, paper=False)
        if exp is None:
            lines.append("expected      none recorded")
        else:
            lines.append(
                f"expected      {exp.outcome} at t={exp.time_s:.4f} s: "
                f"{'reproduced' if same_outcome else 'NOT reproduced'}"
                + ("" if bit_for_bit is None else f", {'bit for bit' if bit_for_bit else 'but not bit for bit'}")
            )
        if args.plot:
            lines.append(f"plot          {args.plot}")
        print("\n".join(lines))
    return 0 if same_outcome is not False and bit_for_bit is not False else 1
