"""Killing by oracles: a bad mutant is killed by the obligation it breaks, one no oracle sees survives."""

from __future__ import annotations

import pytest

from proofs.mutation.kill import Baseline, baseline, judge
from proofs.mutation.mutant import PipelineMutant, pipeline_mutants
from proofs.obligation import Obligation, Outcome
from proofs.records import MutationDetails, MutationWitness
from proofs.results import Verdict
from proofs.run.catalogue import proof_obligations
from spec.configs import CONFIGS, select
from spec.pipeline import pipeline
from spec.supervisor import supervisor_tree, written_tree

CFG = CONFIGS["corrected"]
ORIGINAL = pipeline(CFG.variant, CFG.params, CFG.law, CFG.policy)
MUTANTS = pipeline_mutants(CFG.variant, ORIGINAL, CFG.params, CFG.law, CFG.policy)
ORACLES = [
    ob
    for ob in proof_obligations(select("corrected"))
    if ob.id in ("SUP-PAUSE-ZONE", "SUP-FORWARD-CLEAR", "SUP-NO-TURN-INTO-BLOCKED", "EQ-3")
]
BUDGET_S = 60.0


def _mutant(part: str, path: str, description: str) -> PipelineMutant:
    return next(m for m in MUTANTS if (m.part, m.path) == (part, path) and description in m.description)


@pytest.fixture(scope="module")
def base() -> Baseline:
    """The original's verdicts on the four oracles."""
    return baseline(ORACLES, CFG.variant, lambda _: BUDGET_S, jobs=1)


def _judge(m: PipelineMutant, base: Baseline, oracles: list[Obligation]) -> tuple[Verdict, MutationDetails, object]:
    out = judge(m, ORIGINAL, base, oracles, lambda _: BUDGET_S, 60.0, True, BUDGET_S)
    assert isinstance(out.details, MutationDetails)
    return out.verdict, out.details, out.witness


def test_baseline_notes_which_oracles_read_the_pipeline(base: Baseline) -> None:
    """SMT properties of the tree read the pipeline, the restatement last; the paper's Eq. 3 does not, so no mutant reruns it."""
    ids = [ob.id for ob in base.oracles(ORACLES)]
    assert set(ids[:2]) == {"SUP-NO-TURN-INTO-BLOCKED", "SUP-FORWARD-CLEAR"} and ids[2:] == ["SUP-PAUSE-ZONE"]


def test_turn_into_the_blocked_side_is_killed(base: Baseline) -> None:
    """Turning right where the tree turns left is killed by SUP-NO-TURN-INTO-BLOCKED, with its witness as evidence."""
    verdict, details, _ = _judge(_mutant("tree", "EEEET", "TurnLeft -> TurnRight"), base, base.oracles(ORACLES))
    assert verdict is Verdict.killed and [k.id for k in details.kills] == ["SUP-NO-TURN-INTO-BLOCKED"]
    assert details.kills[0].original is Verdict.proved and "ranges_m=" in details.kills[0].evidence


def test_a_refutation_by_a_restatement_is_no_kill(base: Baseline) -> None:
    """A security zone 5% short of D_s is refuted only by SUP-PAUSE-ZONE (z3: one rule decides it): it survives."""
    verdict, details, _ = _judge(_mutant("tree", "E", "Dmin < R + D_s: D_s -5%"), base, base.oracles(ORACLES))
    assert verdict is Verdict.survived and not details.kills
    assert [r.id for r in details.restated] == ["SUP-PAUSE-ZONE"]


def test_a_refutation_by_a_consequence_is_a_kill(base: Baseline) -> None:
    """Moving forward where the tree backs up is killed by SUP-FORWARD-CLEAR, whose premise z3 shows spans several leaves."""
    verdict, details, _ = _judge(_mutant("tree", "EEEEEE", "Backward -> Forward"), base, base.oracles(ORACLES))
    assert verdict is Verdict.killed and "SUP-FORWARD-CLEAR" in [k.id for k in details.kills]


def test_law_slip_survives_a_tree_property_with_a_witness(base: Baseline) -> None:
    """A 5% faster v_max is invisible to the tree's properties: none is asked (they read the tree alone); it survives."""
    m = _mutant("command", "", "v[state]: v_max_mps +5%")
    verdict, details, witness = _judge(m, base, base.oracles(ORACLES))
    assert verdict is Verdict.survived and not details.kills and details.oracles == 0
    assert isinstance(witness, MutationWitness) and witness.original.v_mps != witness.mutant.v_mps


def test_dropping_the_invalid_reading_guard_is_killed_by_the_fail_safe_requirement() -> None:
    """Without the guard a NaN reading drives the robot: CMD-INVALID-STOP, the fail-safe requirement over (v, omega), kills it."""
    oracles = [ob for ob in proof_obligations(select("corrected")) if ob.id == "CMD-INVALID-STOP"]
    base = baseline(oracles, CFG.variant, lambda _: BUDGET_S, jobs=1)
    verdict, details, _ = _judge(_mutant("tree", "", "removed, else kept"), base, oracles)
    assert verdict is Verdict.killed and [k.id for k in details.kills] == ["CMD-INVALID-STOP"]


def _undecided_on_mutants(budget_s: float) -> Outcome:
    """Proved on the original tree, undecided (a timeout) on any other."""
    mutated = supervisor_tree(CFG.variant, CFG.params) != written_tree(CFG.variant, CFG.params)
    return Outcome(Verdict.unknown if mutated else Verdict.proved)


def test_a_mutant_an_oracle_left_undecided_is_not_a_survivor() -> None:
    """When the only oracle that sees a mutant times out on it, the mutant is undecided, not survived."""
    ob = Obligation(id="SUP-X", kind="smt", statement="x", role="requirement", variant=CFG.variant, check=_undecided_on_mutants)
    base = baseline([ob], CFG.variant, lambda _: BUDGET_S, jobs=1)
    verdict, details, _ = _judge(_mutant("tree", "EEEET", "TurnLeft -> TurnRight"), base, [ob])
    assert verdict is Verdict.unknown and [u.id for u in details.undecided] == ["SUP-X"]
