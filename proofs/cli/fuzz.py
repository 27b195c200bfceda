"""``navproof fuzz``: falsification campaigns for collisions and deadlocks, and the paper run.

Results use the schema of ``navproof prove``; a campaign that finds nothing is ``not_refuted``
with the number of examples it tried, never ``proved``.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from typing import TextIO

from nav_impl.sim.sonar import SONAR_MODELS
from proofs import __version__
from proofs.cli.prove import environment, params_document, selection, write_outputs
from proofs.fuzz import obligations, paper_obligations
from proofs.obligation import Obligation, select_obligations
from proofs.records import FuzzDetails
from proofs.render.table import results_table, summary_line, verdict_matrix
from proofs.results import Result, RunResults
from proofs.run.runner import run_all
from spec.configs import SELECTIONS
from spec.errors import InputError

DEFAULT_SAVE_DIR = "reports/counterexamples"


def register(sub: argparse._SubParsersAction) -> None:
    """Add the subcommand."""
    p = sub.add_parser(
        "fuzz",
        help="falsify collisions and deadlocks in generated worlds",
        description="Hypothesis campaigns SIM-NO-COLLISION and SIM-NO-DEADLOCK per configuration "
        "and sonar model, plus the paper's experiment (SIM-PAPER-EXPERIMENT).",
    )
    p.add_argument("--variant", choices=list(SELECTIONS), default="corrected")
    p.add_argument("--sensor", choices=[*SONAR_MODELS, "all"], default="ray", help="sonar model (default ray)")
    p.add_argument("--examples", type=int, default=100, metavar="N", help="examples per campaign (default 100)")
    p.add_argument("--seed", type=int, default=0, metavar="S", help="hypothesis seed (default 0)")
    p.add_argument(
        "--save",
        default=DEFAULT_SAVE_DIR,
        metavar="DIR",
        help=f"folder for shrunk counterexample scenarios (default {DEFAULT_SAVE_DIR})",
    )
    p.add_argument("--only", nargs="+", default=[], metavar="PATTERN", help="obligation id patterns, e.g. 'SIM-NO-COLL*'")
    p.add_argument("--timeout", type=float, default=900.0, metavar="SECONDS", help="budget per campaign (default 900)")
    p.add_argument("--params", help="TOML parameter file over each configuration's parameters")
    p.add_argument("--json", metavar="FILE", help="write results as JSON")
    p.add_argument("--junit", metavar="FILE", help="write results as JUnit XML")
    p.set_defaults(func=run)


class ProgressBar:
    """Campaign progress on stderr: a redrawn bar on a terminal, plain lines otherwise (or with
    NO_COLOR set), so that CI logs stay readable."""

    def __init__(self, stream: TextIO) -> None:
        self.stream = stream
        self.live = stream.isatty() and not os.environ.get("NO_COLOR")
        self.started = 0.0
        self.label = ""
        self.last_quarter = -1

    def obligation(self, ob: Obligation, i: int, n: int, result: Result | None) -> None:
        """Told by the runner before (result None) and after each obligation."""
        self.label = f"[{i + 1}/{n}] {ob.id} ({ob.variant})"
        if result is None:
            self.started = time.monotonic()
            self.last_quarter = -1
            if not self.live:
                self._line(f"{self.label} started")
            else:
                self._draw(f"{self.label} ...")
            return
        text = f"{self.label} {result.verdict.value} in {result.seconds:.1f} s"
        if self.live:
            self.stream.write("\r" + text.ljust(78) + "\n")
            self.stream.flush()
        else:
            self._line(text)

    def examples(self, ob_id: str, variant: str, done: int, total: int) -> None:
        """Told by a campaign (in its own process) after each example."""
        if self.live:
            width = 24
            fill = int(width * done / max(total, 1))
            self._draw(f"{self.label} [{'#' * fill}{'.' * (width - fill)}] {done}/{total}")
            return
        quarter = 4 * done // max(total, 1)
        if quarter > self.last_quarter and quarter > 0:
            self.last_quarter = quarter
            self._line(f"{self.label} {done}/{total} examples, {time.monotonic() - self.started:.0f} s")

    def _draw(self, text: str) -> None:
        self.stream.write("\r" + text[:78].ljust(78))
        self.stream.flush()

    def _line(self, text: str) -> None:
        self.stream.write(f"navproof fuzz: {text}\n")
        self.stream.flush()


def run(args: argparse.Namespace) -> int:
    """Execute ``fuzz``."""
    if not args.timeout > 0:
        raise InputError(f"timeout={args.timeout!r}: must be a positive number of seconds")
    sel = selection(args.variant, args.params)
    sensors = list(SONAR_MODELS) if args.sensor == "all" else [args.sensor]
    bar = ProgressBar(sys.stderr)
    obs = [
        *obligations(sel, examples=args.examples, seed=args.seed, sensors=sensors, save_dir=args.save, progress=bar.examples),
        *paper_obligations(sel, sensor=sensors[0]),
    ]
    obs = select_obligations(obs, args.only)
    if not obs:
        raise InputError(f"only={args.only!r}: no obligation matches")
    results = run_all(obs, args.timeout, progress=bar.obligation)
    run_results = RunResults(tuple(results), params_document(sel), __version__, environment())
    print(results_table(results))
    if args.variant == "all":
        print("\nverdict matrix (property x variant)\n" + verdict_matrix(results))
    saved = [r.details.scenario_file for r in results if isinstance(r.details, FuzzDetails) and r.details.scenario_file]
    if saved:
        print("\ncounterexamples (replay with 'navproof replay FILE'):\n" + "\n".join(f"  {s}" for s in saved))
    print("\n" + summary_line(results))
    write_outputs(run_results, args.json, args.junit)
    return run_results.exit_code
