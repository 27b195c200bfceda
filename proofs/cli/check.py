"""``navproof check``: run every obligation (symbolic, SMT, falsification, the paper's experiment)
and write the safety report.

Defaults: ``--variant all`` (navproof's ``corrected`` configuration is held to its requirements
and the paper's ``printed`` and ``prose`` configurations are audited beside it), the thorough
budget (``--fast`` is the CI budget: 18 minutes measured on two busy cores, every campaign at ten seeds), the report
in ``reports/``, acceptances from ``navproof-accept.toml`` when that file exists.

Exit codes: 0 PASS (no selected requirement refuted) and PASS WITH ACCEPTED RISKS (every refuted
requirement accepted by its finding's signature); 1 FAIL, PASS WITH ACCEPTED RISKS under
``--strict``, and a run that selects no requirement (NO REQUIREMENTS: nothing was held to one);
2 a usage or input error.
"""

from __future__ import annotations

import argparse
import os
import shlex
import sys
import time
from collections.abc import Sequence
from dataclasses import replace
from datetime import UTC, datetime
from pathlib import Path
from typing import TYPE_CHECKING, TextIO

from proofs.cli.args import add_jobs_argument
from proofs.run.acceptance import DEFAULT_FILE
from spec.configs import SELECTIONS
from spec.errors import InputError

if TYPE_CHECKING:
    from proofs.blackbox.function import BlackBox
    from proofs.obligation import Obligation
    from proofs.report.evidence import Budget, Evidence
    from proofs.results import Result
    from proofs.run.acceptance import Acceptance
    from spec.configs import Selected
    from spec.propfile import PropertyFile

#: Seeds every campaign of check searches (``--seed`` .. ``--seed + SEEDS - 1``).
SEEDS = 10


def budgets(fast: bool, seed: int, jobs: int) -> Budget:
    """The CI budget (``fast``) or the thorough default, both sized for two cores."""
    from nav_impl.sim.sonar import SONAR_MODELS
    from proofs.fuzz.paper import FAST_WORLDS, THOROUGH_WORLDS
    from proofs.report.evidence import Budget

    sensors = SONAR_MODELS
    # Each campaign runs at SEEDS seeds so that its verdict says whether it depends on the seed, on
    # the compiled closed loop (nav_impl.fast): 100 examples a seed, 1,000 a campaign, in the CI
    # budget and 1,000 a seed in the thorough one; each Monte-Carlo campaign runs `episodes` episodes.
    if fast:
        return Budget(
            "fast",
            proof_timeout_s=60.0,
            # Measured: 26-200 s a campaign on two shared cores; a cone episode alone can take 45 s.
            search_timeout_s=600.0,
            examples=100,
            seed=seed,
            seeds=SEEDS,
            sensors=sensors,
            jobs=jobs,
            episodes=1000,
            paper_worlds=FAST_WORLDS,
        )
    return Budget(
        "thorough",
        proof_timeout_s=120.0,
        search_timeout_s=1800.0,
        examples=1000,
        seed=seed,
        seeds=SEEDS,
        sensors=sensors,
        jobs=jobs,
        episodes=20000,
        paper_worlds=THOROUGH_WORLDS,
    )


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the subcommand."""
    p = sub.add_parser(
        "check",
        help="run every obligation and write the safety report",
        description="Run the symbolic, SMT, falsification and paper-experiment obligations and write "
        "report.html, report.md, results.json and junit.xml.",
    )
    p.add_argument("--fast", action="store_true", help="the CI budget (a few minutes on 2 cores)")
    p.add_argument(
        "--variant",
        choices=SELECTIONS,
        default="all",
        help="configurations (all: corrected as requirements, the paper's audited beside it)",
    )
    p.add_argument(
        "--controller",
        metavar="FILE",
        help="a controller file (spec/treefile.py format) to check instead of the built-in variants",
    )
    p.add_argument(
        "--blackbox",
        metavar="MODULE:FUNCTION",
        help="a Python function decide(readings, goal, pose) -> (v, omega) to check instead of the built-in variants "
        "(navproof blackbox's obligations: proved by z3 where it is plain arithmetic, tested otherwise)",
    )
    p.add_argument(
        "--properties",
        metavar="FILE",
        help="user-written properties (TOML, spec/propfile.py format) over the controller's quantities, proved by z3",
    )
    p.add_argument("--out", default="reports", metavar="DIR", help="report folder")
    p.add_argument("--params", metavar="FILE", help="TOML parameter file over each configuration's parameters")
    p.add_argument("--accept", metavar="FILE", help=f"accepted findings (TOML; {DEFAULT_FILE} when it exists)")
    p.add_argument(
        "--strict",
        "--fail-on-accepted-risks",
        dest="strict",
        action="store_true",
        help="accepted risks fail the run (exit 1) instead of PASS WITH ACCEPTED RISKS (exit 0)",
    )
    p.add_argument(
        "--mutation",
        metavar="FILE",
        help="a `navproof mutate --json` results file whose scores the report's mutation section shows",
    )
    p.add_argument("--only", nargs="+", default=[], metavar="PATTERN", help="only obligation ids matching a pattern")
    p.add_argument("--seed", type=int, default=0, help="seed of every falsification campaign")
    add_jobs_argument(p, min(os.cpu_count() or 1, 2), "the cores up to 2")
    p.set_defaults(func=run)


def obligations(
    sel: Sequence[Selected],
    budget: Budget,
    save_dir: Path,
    properties: PropertyFile | None = None,
    blackbox: BlackBox | None = None,
) -> list[Obligation]:
    """Every obligation of the selected configurations, from every backend, of the user's
    properties, and of a black-box controller."""
    from proofs.blackbox.check import CHECK_EFFORT, plan
    from proofs.blackbox.check import obligations as blackbox_obligations
    from proofs.fuzz.monitor import obligations as user_campaigns
    from proofs.run.catalogue import montecarlo_obligations, proof_obligations, search_obligations
    from proofs.smt.userprops import obligations as user_obligations

    if blackbox is not None:
        examples, episodes = CHECK_EFFORT[budget.name]
        steps = plan(blackbox, examples=examples, episodes=episodes, seed=budget.seed, sensor=budget.sensors[0])
        return blackbox_obligations(blackbox, steps)
    return [
        *proof_obligations(sel),
        *(user_obligations(sel, properties) if properties is not None else []),
        *(
            user_campaigns(
                sel, properties, examples=budget.examples, seed=budget.seed, sensors=budget.sensors, save_dir=str(save_dir)
            )
            if properties is not None
            else []
        ),
        *search_obligations(
            sel,
            examples=budget.examples,
            seed=budget.seed,
            seeds=budget.seeds,
            sensors=budget.sensors,
            save_dir=str(save_dir),
            paper_worlds=budget.paper_worlds,
        ),
        *montecarlo_obligations(sel, episodes=budget.episodes, seed=budget.seed, sensors=budget.sensors, save_dir=str(save_dir)),
    ]


def _run_order(obs: Sequence[Obligation]) -> list[Obligation]:
    # Longest kinds first, so the lanes finish together instead of one waiting on a late campaign.
    rank = {"sim": 0, "fuzz": 1, "campaign": 2, "smt": 3, "symbolic": 4}
    return sorted(obs, key=lambda ob: rank.get(ob.kind, len(rank)))


def execute(
    sel: list[Selected],
    budget: Budget,
    out_dir: str | Path,
    acceptances: tuple[Acceptance, ...] = (),
    accept_path: str | None = None,
    only: Sequence[str] = (),
    selection_name: str = "all",
    command: str = "navproof check",
    progress_stream: TextIO | None = None,
    strict: bool = False,
    mutation: tuple[Result, ...] = (),
    mutation_file: str | None = None,
    properties: PropertyFile | None = None,
    blackbox: BlackBox | None = None,
) -> Evidence:
    """Run a check and publish its report; returns the evidence the report was rendered from.
    With ``blackbox`` the run checks that function alone (``sel`` is empty)."""
    from proofs.obligation import select_obligations
    from proofs.render.progress import Progress
    from proofs.report import write_report
    from proofs.report.evidence import Evidence
    from proofs.report.publish import Staging
    from proofs.run.acceptance import judge
    from proofs.run.record import run_record
    from proofs.run.runner import run as run_obligations
    from spec.supervisor import supervisor_tree

    started = datetime.now(UTC).strftime("%Y-%m-%d %H:%M:%S UTC")
    t0 = time.monotonic()
    staging = Staging(out_dir)
    try:
        obs = select_obligations(obligations(sel, budget, staging.path / "scenarios", properties, blackbox), only)
        if not obs:
            raise InputError(f"only={list(only)!r}: no obligation matches")
        with Progress(progress_stream or sys.stderr, len(obs)) as progress:
            progress.message(f"navproof check ({budget.name}): {len(obs)} obligations on {budget.jobs} lane(s)")
            order = _run_order(obs)
            ran = run_obligations(
                order,
                lambda ob: budget.proof_timeout_s if ob.kind in ("symbolic", "smt") else budget.search_timeout_s,
                budget.jobs,
                progress,
            )
            by_ob = {id(ob): r for ob, r in zip(order, ran)}
            # Counterexamples were saved in the staging folder; results name where they will be.
            results = tuple(staging.relocate(by_ob[id(ob)]) for ob in obs)
            judgement = judge(results, acceptances, strict)
            ev = Evidence(
                run=replace(run_record(results, sel, blackbox), judged=judgement.record),
                judgement=judgement,
                acceptances=acceptances,
                accept_file=accept_path,
                trees={s.config.name: supervisor_tree(s.config.variant, s.config.params) for s in sel},
                budget=budget,
                selection=selection_name,
                only=tuple(only),
                command=command,
                started_utc=started,
                wall_seconds=time.monotonic() - t0,
                mutation=mutation,
                mutation_file=mutation_file,
            )
            progress.message(f"writing the report to {out_dir}")
            write_report(ev, staging.path)
            staging.publish()
        return ev
    finally:
        staging.discard()


def _command(args: argparse.Namespace) -> str:
    """The command line that reproduces this check, for the report."""
    words = ["navproof", "check", *(["--fast"] if args.fast else [])]
    if args.blackbox:
        words += ["--blackbox", args.blackbox]
    else:
        words += ["--controller", args.controller] if args.controller else ["--variant", args.variant]
    words += ["--out", args.out]
    for flag, value in (
        ("--params", args.params),
        ("--properties", args.properties),
        ("--accept", args.accept),
        ("--mutation", args.mutation),
    ):
        if value:
            words += [flag, value]
    if args.only:
        words += ["--only", *args.only]
    words += ["--seed", str(args.seed), *(["--strict"] if args.strict else [])]
    return " ".join(shlex.quote(w) for w in words)


def _blackbox_arg(args: argparse.Namespace) -> BlackBox | None:
    """The ``--blackbox`` function at ``--params`` (navproof's own parameters by default), or None."""
    if not args.blackbox:
        return None
    from proofs.blackbox.function import black_box, load_function
    from proofs.cli.args import params_arg
    from spec.params import CORRECTED

    for flag, value in (("controller", args.controller), ("properties", args.properties), ("mutation", args.mutation)):
        if value:
            raise InputError(f"{flag}={value!r}: --blackbox checks one Python function; drop --{flag}")
    if args.variant != "all":
        raise InputError(f"variant={args.variant!r}: --blackbox checks one Python function; drop --variant")
    return black_box(load_function(args.blackbox), params_arg(args.params, CORRECTED), args.blackbox)


def run(args: argparse.Namespace) -> int:
    """Execute ``check``."""
    from proofs.cli.args import acceptances_arg, jobs_arg, properties_arg
    from proofs.cli.paths import output_dir
    from proofs.render.progress import clock
    from proofs.render.table import closing_lines, judged_summary_line
    from proofs.report.mutation import mutation_results
    from proofs.results import RESULT_KINDS
    from proofs.run.selection import select_configs, select_controller

    jobs_arg(args)
    output_dir(args.out, "out")
    if args.controller and args.variant != "all":
        raise InputError(f"variant={args.variant!r}: --controller checks one controller file; drop --variant")
    box = _blackbox_arg(args)
    if box is not None:
        sel, selection, props = [], box.name, None
    else:
        sel = select_controller(args.controller, args.params) if args.controller else select_configs(args.variant, args.params)
        selection = sel[0].config.name if args.controller else args.variant
        props = properties_arg(args.properties, sel)
    acceptances, accept_path = acceptances_arg(args.accept)
    budget = budgets(args.fast, args.seed, args.jobs)
    mutation = mutation_results(Path(args.mutation)) if args.mutation else ()
    ev = execute(
        sel,
        budget,
        args.out,
        acceptances,
        accept_path,
        args.only,
        selection,
        _command(args),
        strict=args.strict,
        mutation=mutation,
        mutation_file=args.mutation,
        properties=props,
        blackbox=box,
    )
    results = ev.run.results
    j = ev.judgement
    print(judged_summary_line(results, j))
    for kind in RESULT_KINDS:
        rs = [r for r in results if r.kind == kind]
        if rs:
            print(
                f"  {kind:<8} {len(rs):>4}  "
                + ", ".join(f"{sum(r.verdict.value == v for r in rs)} {v}" for v in dict.fromkeys(r.verdict.value for r in rs))
            )
    for line in closing_lines(j):
        print(line)
    print(
        f"{j.overall.line()} (exit {j.overall.exit_code}) in {clock(ev.wall_seconds)}; report: {Path(args.out) / 'report.html'}"
    )
    return ev.exit_code
