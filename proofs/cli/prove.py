"""``navproof prove``: run the symbolic and SMT obligations and print a verdict table."""

from __future__ import annotations

import argparse
import math
import os
import sys

from proofs.cli import outputs
from proofs.cli.args import add_jobs_argument, add_properties_argument, add_variant_or_controller, jobs_arg
from spec.configs import SELECTIONS
from spec.errors import InputError


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the subcommand."""
    p = sub.add_parser(
        "prove",
        help="prove the equations and supervisor properties",
        description="Run symbolic (sympy) and SMT (z3) obligations.",
    )
    add_variant_or_controller(p, choices=SELECTIONS, default="corrected", help="configurations")
    p.add_argument("--only", nargs="+", default=[], metavar="PATTERN", help="obligation id patterns, e.g. 'EQ-*'")
    p.add_argument(
        "--timeout",
        type=float,
        default=60.0,
        metavar="SECONDS",
        help="budget per obligation (z3 work at 2,000,000 units a second)",
    )
    p.add_argument("--params", metavar="FILE", help="TOML parameter file over each configuration's parameters")
    add_properties_argument(p)
    add_jobs_argument(p, min(os.cpu_count() or 1, 2), "the cores up to 2")
    outputs.add_arguments(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Execute ``prove``."""
    from proofs.cli.args import properties_arg, selected_arg
    from proofs.obligation import select_obligations
    from proofs.render.progress import Progress
    from proofs.render.table import results_table, summary_line, verdict_matrix
    from proofs.run.catalogue import proof_obligations
    from proofs.run.record import run_record
    from proofs.run.runner import run as run_obligations

    if not args.timeout > 0 or not math.isfinite(args.timeout):
        raise InputError(f"timeout={args.timeout!r}: must be a positive number of seconds")
    jobs = jobs_arg(args)
    outputs.validate(args)
    sel = selected_arg(args)
    props = properties_arg(args.properties, sel)
    found = proof_obligations(sel)
    if props is not None:
        from proofs.smt.userprops import obligations as user_obligations

        found += user_obligations(sel, props)
    obligations = select_obligations(found, args.only)
    if not obligations:
        raise InputError(f"only={args.only!r}: no obligation matches")
    with Progress(sys.stderr, len(obligations)) as progress:
        results = run_obligations(obligations, lambda _: args.timeout, jobs=jobs, display=progress)
    record = run_record(results, sel)
    print(results_table(results))
    if args.variant == "all" and not args.controller:
        matrix = verdict_matrix([r for r in results if r.kind == "smt"])
        if matrix:
            print("\nverdict matrix (property x variant)\n" + matrix)
    print("\n" + summary_line(results))
    outputs.write(record, args)
    return record.exit_code
