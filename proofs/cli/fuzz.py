"""``navproof fuzz``: falsification campaigns for collisions and deadlocks, and the paper run.

Results use the schema of ``navproof prove``; a campaign that finds nothing is ``not_refuted``
with the number of examples it tried, never ``proved``. As in ``navproof check``, findings are
judged against the accepted findings (``--accept FILE``, else ``navproof-accept.toml`` when it
exists), and counterexamples are saved where ``check`` publishes its own: ``reports/scenarios/``.
"""

from __future__ import annotations

import argparse
import math
import sys

from proofs.cli import outputs
from proofs.cli.args import DeferredChoices, add_variant_or_controller, sonar_models
from proofs.run.acceptance import DEFAULT_FILE
from spec.configs import SELECTIONS
from spec.errors import InputError

#: The folder ``navproof check`` publishes its counterexamples in (``--out`` default + ``scenarios``).
DEFAULT_SAVE_DIR = "reports/scenarios"


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the subcommand."""
    p = sub.add_parser(
        "fuzz",
        help="falsify collisions and deadlocks in generated worlds",
        description="Hypothesis campaigns SIM-NO-COLLISION and SIM-NO-DEADLOCK per configuration "
        "and sonar model, plus the paper's experiment (SIM-PAPER-EXPERIMENT).",
    )
    add_variant_or_controller(p, choices=SELECTIONS, default="corrected", help="configurations")
    p.add_argument(
        "--sensor",
        choices=DeferredChoices(lambda: (*sonar_models(), "all")),
        default="ray",
        metavar="MODEL",
        help="sonar model: %(choices)s",
    )
    p.add_argument("--examples", type=int, default=100, metavar="N", help="examples per campaign")
    p.add_argument("--seed", type=int, default=0, metavar="S", help="hypothesis seed (the same seed draws the same examples)")
    p.add_argument("--seeds", type=int, default=1, metavar="K", help="search at seeds S .. S+K-1 and report the verdict's rate")
    p.add_argument("--save", default=DEFAULT_SAVE_DIR, metavar="DIR", help="folder for shrunk counterexample scenarios")
    p.add_argument("--only", nargs="+", default=[], metavar="PATTERN", help="obligation id patterns, e.g. 'SIM-NO-COLL*'")
    p.add_argument("--timeout", type=float, default=900.0, metavar="SECONDS", help="budget per campaign")
    p.add_argument("--params", metavar="FILE", help="TOML parameter file over each configuration's parameters")
    p.add_argument("--accept", metavar="FILE", help=f"accepted findings (TOML; {DEFAULT_FILE} when it exists)")
    outputs.add_arguments(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Execute ``fuzz``."""
    from proofs.cli.args import acceptances_arg, selected_arg
    from proofs.cli.paths import output_dir
    from proofs.obligation import select_obligations
    from proofs.records import FuzzDetails
    from proofs.render.progress import Progress
    from proofs.render.table import results_table, summary_line, verdict_matrix
    from proofs.run.acceptance import judge
    from proofs.run.catalogue import search_obligations
    from proofs.run.record import run_record
    from proofs.run.runner import run as run_obligations

    if not args.timeout > 0 or not math.isfinite(args.timeout):
        raise InputError(f"timeout={args.timeout!r}: must be a positive number of seconds")
    if args.examples < 1:
        raise InputError(f"examples={args.examples!r}: must be at least 1")
    if not 1 <= args.seeds <= 1000:
        raise InputError(f"seeds={args.seeds!r}: must be from 1 to 1000")
    output_dir(args.save, "save")
    outputs.validate(args)
    sel = selected_arg(args)
    acceptances, _ = acceptances_arg(args.accept)
    sensors = list(sonar_models()) if args.sensor == "all" else [args.sensor]
    found = search_obligations(sel, examples=args.examples, seed=args.seed, seeds=args.seeds, sensors=sensors, save_dir=args.save)
    obs = select_obligations(found, args.only)
    if not obs:
        raise InputError(f"only={args.only!r}: no obligation matches")
    with Progress(sys.stderr, len(obs)) as progress:
        results = run_obligations(obs, lambda _: args.timeout, display=progress)
    record = run_record(results, sel)
    print(results_table(results))
    if args.variant == "all" and not args.controller:
        print("\nverdict matrix (property x variant)\n" + verdict_matrix(results))
    saved = [r.details.scenario_file for r in results if isinstance(r.details, FuzzDetails) and r.details.scenario_file]
    if saved:
        print("\ncounterexamples (replay with 'navproof replay FILE'):\n" + "\n".join(f"  {s}" for s in saved))
    judgement = judge(results, acceptances)
    for r, a in judgement.accepted:
        print(f"ACCEPTED  {r.id} ({r.variant}): {a.reason}")
    for a, _ in judgement.stale:
        print(f"STALE  {a.key} ({a.where}): the finding it accepts is no longer reported")
    print("\n" + summary_line(results))
    outputs.write(record, args)
    return judgement.exit_code
