"""``navproof campaign -n EPISODES``: Monte-Carlo episodes in random worlds, on every core asked for.

One ``SIM-MC-NO-COLLISION-<SENSOR>`` result (kind ``campaign``) per configuration and sonar model:
outcome rates with 95 % Wilson intervals, the worst episodes by clearance, and every collision and
deadlock saved as a scenario file that ``navproof replay`` reproduces. Results use the schema of
``navproof check``; findings are judged against the accepted findings as in ``fuzz``.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from functools import partial

from proofs.cli import outputs
from proofs.cli.args import DeferredChoices, add_variant_or_controller, sonar_models
from proofs.run.acceptance import DEFAULT_FILE
from spec.configs import SELECTIONS
from spec.errors import InputError

#: Most workers ``--workers`` may ask for.
MAX_WORKERS = 256
#: Most episodes one campaign may run (a mistyped -n must not run for weeks).
MAX_EPISODES = 100_000_000


def _families() -> tuple[str, ...]:
    from navproof.plugins import install
    from proofs.fuzz.worlds import families

    install()
    return (*families(), "all")


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the subcommand."""
    p = sub.add_parser(
        "campaign",
        help="Monte-Carlo episodes in random worlds: outcome rates with confidence intervals",
        description="Run independent closed-loop episodes in random worlds of the generated families on local "
        "processes, ray or dask; print outcome rates with 95%% Wilson intervals, the worst episodes by clearance, "
        "and save every failure as a replayable scenario.",
    )
    p.add_argument(
        "-n", "--episodes", type=int, required=True, metavar="EPISODES", help="episodes per configuration and sonar model"
    )
    add_variant_or_controller(p, choices=SELECTIONS, default="corrected", help="configurations")
    p.add_argument(
        "--sensor",
        choices=DeferredChoices(lambda: (*sonar_models(), "all")),
        default="ray",
        metavar="MODEL",
        help="sonar model: %(choices)s",
    )
    p.add_argument(
        "--family",
        action="append",
        choices=DeferredChoices(_families),
        metavar="F",
        help="world family, repeatable: %(choices)s (default all)",
    )
    p.add_argument("--seed", type=int, default=0, metavar="S", help="seed: episode i's world depends on (seed, i) only")
    p.add_argument("--workers", type=int, default=os.cpu_count() or 1, metavar="K", help="worker processes")
    p.add_argument("--backend", choices=("local", "ray", "dask"), default="local", help="where the episodes run")
    p.add_argument("--save", default="reports/scenarios", metavar="DIR", help="folder for the failures' scenario files")
    p.add_argument("--params", metavar="FILE", help="TOML parameter file over each configuration's parameters")
    p.add_argument("--accept", metavar="FILE", help=f"accepted findings (TOML; {DEFAULT_FILE} when it exists)")
    outputs.add_arguments(p)
    p.set_defaults(func=run)


def _check(args: argparse.Namespace) -> None:
    if not 1 <= args.episodes <= MAX_EPISODES:
        raise InputError(f"episodes={args.episodes!r}: must be from 1 to {MAX_EPISODES}")
    if not 1 <= args.workers <= MAX_WORKERS:
        raise InputError(f"workers={args.workers!r}: must be from 1 to {MAX_WORKERS}")
    if args.seed < 0:
        raise InputError(f"seed={args.seed!r}: must be a non-negative integer")


def run(args: argparse.Namespace) -> int:
    """Execute ``campaign``."""
    from proofs.cli.args import acceptances_arg, selected_arg
    from proofs.cli.paths import output_dir
    from proofs.fuzz.backends import backend
    from proofs.fuzz.montecarlo import obligations, run_montecarlo
    from proofs.fuzz.worlds import FAMILIES
    from proofs.render.progress import Progress
    from proofs.render.table import campaign_table, summary_line
    from proofs.run.acceptance import judge
    from proofs.run.record import run_record
    from proofs.run.runner import outcome_result

    _check(args)
    output_dir(args.save, "save")
    outputs.validate(args)
    engine = backend(args.backend, args.workers)
    sel = selected_arg(args)
    acceptances, _ = acceptances_arg(args.accept)
    sensors = list(sonar_models()) if args.sensor == "all" else [args.sensor]
    families = FAMILIES if not args.family or "all" in args.family else tuple(dict.fromkeys(args.family))
    obs = obligations(sel, episodes=args.episodes, seed=args.seed, sensors=sensors, save_dir=args.save)
    results = []
    with Progress(sys.stderr, len(obs)) as progress:
        progress.message(f"navproof campaign: {args.episodes} episodes x {len(obs)} on {args.workers} {engine.name} worker(s)")
        for ob, (s, sensor) in zip(obs, [(s, m) for s in sel for m in sensors]):
            progress.started(ob)
            t0 = time.monotonic()
            out = run_montecarlo(
                s.config,
                sensor,
                episodes=args.episodes,
                seed=args.seed,
                families=families,
                workers=args.workers,
                backend=engine,
                save_dir=args.save,
                progress=partial(progress.advanced, ob),
            )
            result = outcome_result(ob, out, time.monotonic() - t0)
            results.append(result)
            progress.finished(ob, result)
    record = run_record(results, sel)
    print(campaign_table(results))
    print("\n" + summary_line(results))
    judgement = judge(results, acceptances)
    for r, a in judgement.accepted:
        print(f"ACCEPTED  {r.id} ({r.variant}): {a.signature.line()}")
    outputs.write(record, args)
    return judgement.exit_code
