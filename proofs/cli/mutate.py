"""``navproof mutate``: how many one-slip bugs of a controller (a built-in variant or a user's tree
file, ``--controller``) the evidence (``prove`` plus ``check``'s falsification budget) catches, per
layer, with every survivor's distinguishing witness.

Score = killed / (mutants not proved equivalent); a mutant whose equivalence is unknown stays in
the denominator. Exit (``proofs.mutation.gate``): 0 when no tree or pipeline layer judged scores
under its recorded floor (98% without a record) and no mutant the recorded full run killed by proof
is left unkilled, 1 otherwise, 2 usage errors.
"""

from __future__ import annotations

import argparse
import fnmatch
import os
import sys
from collections import Counter
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

from proofs.cli import outputs
from proofs.cli.args import add_jobs_argument, add_variant_or_controller, jobs_arg, selected_arg
from spec.configs import CONFIGS
from spec.errors import InputError

if TYPE_CHECKING:
    from proofs.results import Result

LAYER_CHOICES = ("tree", "pipeline", "sim", "all")

#: Seconds z3 gets to decide one mutant's equivalence, per budget.
EQUIVALENCE_S = {"fast": 10.0, "thorough": 60.0}


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the subcommand."""
    p = sub.add_parser(
        "mutate",
        help="score the evidence on one-slip mutants of the controller",
        description="Make one-slip mutants of a configuration's pipeline (a built-in variant or a controller file), "
        "prove which are equivalent, and count how many the obligations of prove and check's falsification budget kill.",
    )
    add_variant_or_controller(p, choices=tuple(CONFIGS), default="corrected", help="configuration to mutate")
    p.add_argument("--params", metavar="FILE", help="TOML parameter file over the configuration's parameters")
    p.add_argument("--layer", choices=LAYER_CHOICES, default="tree", help="where the slips are made")
    p.add_argument(
        "--budget",
        choices=("fast", "thorough"),
        default="fast",
        help="fast: check --fast's budget, stop at the first kill; thorough: check's budget, every oracle",
    )
    p.add_argument("--only", nargs="+", default=[], metavar="PATTERN", help="only mutant ids matching a pattern")
    p.add_argument(
        "--record-killed",
        action="store_true",
        help="record this full layer run's floor and kills as the ones the gate expects (proofs/mutation/killed.json)",
    )
    p.add_argument(
        "--fresh",
        action="store_true",
        help="judge every mutant again (by default a run resumes from the journal of an earlier run of this source and options)",
    )
    add_jobs_argument(p, os.cpu_count() or 1, "every core")
    outputs.add_arguments(p)
    p.set_defaults(func=run)


def score_lines(results: Sequence[Result]) -> list[str]:
    """Per layer: killed / non-equivalent over the mutants judged of the layer's, then survivors, unknowns
    and equivalents, one line each."""
    from proofs.mutation.gate import SCORED_LAYERS, TARGET
    from proofs.records import MutationDetails
    from proofs.results import Verdict

    lines = []
    layers = dict.fromkeys(r.details.layer for r in results if isinstance(r.details, MutationDetails))
    for layer in layers:
        rs = [r for r in results if isinstance(r.details, MutationDetails) and r.details.layer == layer]
        n = {v: sum(r.verdict is v for r in rs) for v in Verdict}
        scored = len(rs) - n[Verdict.equivalent]
        pct = f"{100.0 * n[Verdict.killed] / scored:.1f}%" if scored else "n/a"
        unknown_eq = sum(r.details.equivalence == "unknown" for r in rs if isinstance(r.details, MutationDetails))
        total = max(r.details.layer_mutants for r in rs if isinstance(r.details, MutationDetails))
        judged = f"{len(rs)} of {total}" if total else f"{len(rs)} of an unrecorded number of"
        whole = not total or len(rs) == total
        partial = "" if whole else "; PARTIAL: not the layer's score"
        undecided = n[Verdict.unknown] + n[Verdict.error]
        lines.append(
            f"{layer}: score {n[Verdict.killed]}/{scored} = {pct} ({judged} mutants judged: {n[Verdict.killed]} killed, "
            f"{n[Verdict.survived]} survived, {n[Verdict.equivalent]} equivalent, {undecided} undecided; "
            f"equivalence unknown for {unknown_eq}, kept in the score{partial})"
        )
        if layer in SCORED_LAYERS and scored:
            met = "met" if n[Verdict.killed] / scored >= TARGET else "not met"
            lines.append(
                f"  issue 13's target for the {layer} layer, {TARGET:.0%}: {met}" + ("" if whole else " on the mutants judged")
            )
    for title, verdicts in (("survived", (Verdict.survived,)), ("undecided", (Verdict.unknown, Verdict.error))):
        for r in results:
            if r.verdict in verdicts:
                lines.append(f"  {title} {r.id} {r.statement}")
                lines.append(f"      {r.message}" + (f"; witness: {r.witness_line()}" if r.witness is not None else ""))
    for r in results:
        if r.verdict is Verdict.equivalent:
            lines.append(f"  equivalent {r.id} {r.statement} ({r.message})")
    return lines


def _cache_dir() -> Path:
    """Where the original's verdicts are kept between runs (keyed by a digest of the source)."""
    return Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "navproof"


def _inputs(args: argparse.Namespace) -> bytes:
    """What the original's verdicts depend on beyond navproof's source: the controller and parameter files."""
    return b"\0".join(Path(f).read_bytes() for f in (args.controller, args.params) if f)


def run(args: argparse.Namespace) -> int:
    """Execute ``mutate``."""
    from nav_impl.sim.sonar import SONAR_MODELS
    from proofs.cli.check import budgets
    from proofs.mutation.gate import gate, record
    from proofs.mutation.journal import Journal, digest, resumed
    from proofs.mutation.kill import baseline, budget, mutant_obligation, sim_obligation, sim_oracles
    from proofs.mutation.mutant import LAYERS, pipeline_mutants
    from proofs.mutation.sim import SIM_MUTANTS
    from proofs.obligation import Obligation
    from proofs.render.progress import Progress
    from proofs.run.catalogue import proof_obligations, search_obligations
    from proofs.run.record import run_record
    from proofs.run.runner import run as run_obligations
    from spec.pipeline import pipeline

    jobs_arg(args)
    outputs.validate(args)
    sel = selected_arg(args)
    cfg = sel[0].config
    budget_ = budgets(args.budget == "fast", 0, args.jobs)
    # A simulator slip cannot change a proof about the controller: the sim layer alone asks only the searches.
    oracles = [
        *(proof_obligations(sel) if args.layer != "sim" else ()),
        *search_obligations(sel, examples=budget_.examples, seed=budget_.seed, sensors=SONAR_MODELS, save_dir=None),
    ]

    def budget_of(ob: Obligation) -> float:
        return budget_.proof_timeout_s if ob.kind in ("symbolic", "smt") else budget_.search_timeout_s

    layers = (*LAYERS, "sim") if args.layer == "all" else (args.layer,)
    original = pipeline(cfg.variant, cfg.params, cfg.law, cfg.policy)

    def wanted(mutant_id: str) -> bool:
        # An id names itself: a distance mutant's "[0]" is no character class.
        return not args.only or any(mutant_id == pat or fnmatch.fnmatchcase(mutant_id, pat) for pat in args.only)

    every = pipeline_mutants(cfg.variant, original, cfg.params, cfg.law, cfg.policy, layers)
    totals = Counter(m.layer for m in every) + Counter("sim" for _ in SIM_MUTANTS if "sim" in layers)
    mutants = [m for m in every if wanted(m.id)]
    sims = [m for m in SIM_MUTANTS if "sim" in layers and wanted(m.id)]
    if not mutants and not sims:
        raise InputError(f"only={args.only!r}: no mutant matches")
    with Progress(sys.stderr, len(oracles)) as progress:
        progress.message(f"navproof mutate: the original's {len(oracles)} obligations on {args.jobs} lane(s)")
        base = baseline(oracles, cfg.variant, budget_of, args.jobs, progress, cache=_cache_dir(), extra=_inputs(args))
    asked = base.oracles(oracles)
    eq_s = EQUIVALENCE_S[args.budget]
    obs = [mutant_obligation(m, original, base, asked, budget_of, eq_s, args.budget == "thorough", sel[0].role) for m in mutants]
    harness = sim_oracles(oracles)
    obs += [sim_obligation(m, base, harness, budget_of, sel[0].role, cfg.name) for m in sims]
    limit = max(budget(eq_s, asked, budget_of), budget(0.0, harness, budget_of) if sims else 0.0)
    journal = Journal(_cache_dir() / f"mutate-journal-{digest(base.digest, cfg.name, args.budget, repr(eq_s))}.jsonl")
    if args.fresh and journal.path.exists():
        journal.path.unlink()
    todo, kept = resumed(obs, journal)
    with Progress(sys.stderr, len(todo)) as progress:
        progress.message(
            f"navproof mutate: {len(obs)} mutants ({', '.join(layers)}) against {len(asked)} oracles that read the pipeline "
            f"(of {len(oracles)}) on {args.jobs} lane(s)"
            + (f"; {len(kept)} judged by an earlier run of this source, from its journal (--fresh: judge again)" if kept else "")
        )
        judged = {r.id: r for r in run_obligations(todo, lambda _: limit, args.jobs, journal.display(progress))}
    results = [with_total(kept[ob.id] if ob.id in kept else judged[ob.id], totals) for ob in obs]
    for line in score_lines(results):
        print(line)
    if args.record_killed:
        print(f"recorded the kills of {', '.join(record(results, cfg.name))} as {cfg.name}'s")
    verdict = gate(results, cfg.name)
    for line in verdict.lines():
        print(line)
    outputs.write(run_record(results, sel), args)
    return verdict.exit_code


def with_total(r: Result, totals: Counter[str]) -> Result:
    """``r`` saying how many mutants its layer has in all (judged in this run or not)."""
    from dataclasses import replace

    from proofs.records import MutationDetails

    if not isinstance(r.details, MutationDetails):
        return r
    return replace(r, details=replace(r.details, layer_mutants=totals[r.details.layer]))


__all__ = ["register", "run", "score_lines"]
