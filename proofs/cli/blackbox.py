"""``navproof blackbox``: check a Python function ``decide(readings, goal, pose) -> (v, omega)``."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the subcommand."""
    p = sub.add_parser(
        "blackbox",
        help="check a black-box Python controller",
        description="Check a Python function decide(readings, goal, pose) -> (v, omega) against the command-level "
        "properties (proved by z3 where the function is plain arithmetic, property-tested otherwise) and in "
        "closed-loop campaigns of the reference simulator (slower than a built-in controller's compiled loop).",
    )
    p.add_argument("controller", metavar="MODULE:FUNCTION", help="e.g. mypkg.ctl:decide or path/ctl.py:decide")
    p.add_argument("--params", metavar="FILE", help="TOML parameter file over navproof's own parameters")
    p.add_argument("--examples", type=int, default=500, metavar="N", help="property-test examples per property")
    p.add_argument("--episodes", type=int, default=20, metavar="N", help="episodes per closed-loop campaign (0: none)")
    p.add_argument("--seed", type=int, default=0, help="seed of the tests and campaigns")
    p.add_argument("--no-symbolic", action="store_true", help="test every property, prove none")
    p.add_argument("--z3-seconds", type=float, default=30.0, metavar="SECONDS", help="z3 time per property before testing it")
    p.add_argument("--out", metavar="DIR", help="write blackbox.md, results.json and junit.xml there")
    p.add_argument("--json", metavar="FILE", help="write the results as JSON (the results schema, proofs/results.schema.json)")
    p.add_argument("--junit", metavar="FILE", help="write the results as JUnit XML")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Execute ``blackbox``."""
    from proofs.blackbox.check import check_box
    from proofs.blackbox.function import black_box, load_function
    from proofs.cli.args import params_arg
    from proofs.cli.paths import output_dir
    from proofs.render.atomic import write_text_atomic
    from proofs.render.junit import junit_xml
    from spec.errors import InputError
    from spec.params import CORRECTED

    if args.examples < 1 or args.episodes < 0 or not args.z3_seconds > 0:
        raise InputError(
            f"examples={args.examples!r} episodes={args.episodes!r} z3_seconds={args.z3_seconds!r}: "
            "need examples >= 1, episodes >= 0 and a positive z3 time"
        )
    if args.out is not None:
        output_dir(args.out, "out")
    box = black_box(load_function(args.controller), params_arg(args.params, CORRECTED), args.controller)
    report = check_box(
        box,
        examples=args.examples,
        episodes=args.episodes,
        seed=args.seed,
        symbolic=not args.no_symbolic,
        check_s=args.z3_seconds,
        progress=lambda pid: print(f"checking {pid} ...", file=sys.stderr),
    )
    print(report.table())
    run = report.run_results()
    out = Path(args.out) if args.out is not None else None
    for path, text in (
        (out and out / "blackbox.md", report.markdown),
        (out and out / "results.json", run.dumps),
        (out and out / "junit.xml", lambda: junit_xml(run.results)),
        (args.json and Path(args.json), run.dumps),
        (args.junit and Path(args.junit), lambda: junit_xml(run.results)),
    ):
        if path:
            write_text_atomic(path, text())
    return report.exit_code
