"""What one ``navproof check`` produced: the results plus the context the report renders.

The report is a function of this object alone, so nothing in it is typed by hand.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

from proofs.results import Result, RunResults
from proofs.run.acceptance import Acceptance, Judgement
from spec.rules import Tree


@dataclass(frozen=True)
class Budget:
    """How much effort a check spends: per-obligation time limits and search sizes."""

    name: str  # "fast" (the CI budget) or "thorough" (the default)
    proof_timeout_s: float  # per symbolic / SMT obligation
    search_timeout_s: float  # per falsification campaign or simulated experiment
    examples: int  # hypothesis examples per falsification campaign and seed
    seed: int  # first seed of every falsification campaign
    seeds: int  # seeds each campaign searches (seed .. seed + seeds - 1), for its seed stability
    sensors: tuple[str, ...]  # sonar models the campaigns search with
    jobs: int  # parallel worker lanes
    episodes: int = 0  # episodes per Monte-Carlo campaign (0: none run)
    paper_worlds: int | None = None  # generated worlds per configuration of the paper's experiment (None: its fast default)


@dataclass(frozen=True)
class Evidence:
    """A finished check: results, how they were judged, and how they were produced."""

    run: RunResults
    judgement: Judgement
    acceptances: tuple[Acceptance, ...]
    accept_file: str | None
    trees: Mapping[str, Tree]  # configuration name -> the guarded rule tree that ran
    budget: Budget
    selection: str  # the --variant argument
    only: tuple[str, ...]  # --only patterns (empty: everything)
    command: str
    started_utc: str
    wall_seconds: float
    scenario_dir: str = "scenarios"  # where counterexample scenarios sit, relative to the report
    mutation: tuple[Result, ...] = ()  # the latest ``navproof mutate --json`` results (check --mutation)
    mutation_file: str | None = None

    @property
    def exit_code(self) -> int:
        """The overall verdict's exit code (``proofs.records.OverallVerdict``)."""
        return self.judgement.exit_code
