"""Mutation results in the shared schema: kind ``mutation``, verdicts killed, survived, equivalent."""

from __future__ import annotations

import json

import pytest

from proofs.records import Decided, MutationDetails, MutationWitness, OracleVerdict
from proofs.results import Result, RunResults, Verdict

WITNESS = MutationWitness((0.5,) * 8, 1.0, 0.25, Decided("Backward", -0.3, 0.0), Decided("TurnLeft", 0.1, 0.2))
DETAILS = MutationDetails(
    "tree",
    "tree",
    "leaf-state",
    "EEEEEE",
    "Backward -> TurnLeft",
    "different",
    kills=(OracleVerdict("SUP-TURN-OPEN-SIDE", "corrected", "smt", Verdict.proved, Verdict.refuted, "ranges_m=[...]"),),
    oracles=1,
)


def test_mutation_result_round_trips_through_the_schema() -> None:
    """A killed mutant with its witness and details is written, validated against the schema and read back equal."""
    r = Result(
        "MUT-TREE-LEAF-STATE-0", "mutation", "corrected", "requirement", Verdict.killed, 1.0, "tree: x", WITNESS, "", DETAILS
    )
    run = RunResults((r,), {}, "0", {})
    assert RunResults.from_json(json.loads(run.dumps())).results == (r,)


def test_an_obligation_cannot_be_killed() -> None:
    """Only a mutant is killed, survives or is equivalent: an SMT obligation with such a verdict is refused."""
    with pytest.raises(AssertionError):
        Result("SUP-TOTAL", "smt", "corrected", "requirement", Verdict.killed, 1.0, "x")


def test_the_score_line_of_a_partial_run_says_it_is_partial() -> None:
    """Ten of a layer's 295 mutants print as 10 of 295 judged, marked as not the layer's score."""
    from dataclasses import replace

    from proofs.cli.mutate import score_lines

    r = Result("MUT-0", "mutation", "corrected", "requirement", Verdict.killed, 1.0, "tree: x", None, "", DETAILS)
    rs = [replace(r, id=f"MUT-{i}", details=replace(DETAILS, layer_mutants=295)) for i in range(10)]
    assert "10 of 295 mutants judged" in score_lines(rs)[0] and "PARTIAL" in score_lines(rs)[0]
