"""The journal of a mutation run: decided mutants are kept as they finish and taken by the next run."""

from __future__ import annotations

from pathlib import Path

from proofs.mutation.journal import Journal, resumed
from proofs.obligation import Obligation, Outcome
from proofs.records import MutationDetails
from proofs.results import MUTATION, Result, Verdict

DETAILS = MutationDetails("tree", "tree", "leaf-state", "EEEEEE", "Backward -> TurnLeft", "different")


def _obligation(mid: str) -> Obligation:
    return Obligation(mid, MUTATION, "x", "requirement", "corrected", lambda _: Outcome(Verdict.survived), stage="tree")


def _result(mid: str, verdict: Verdict) -> Result:
    return Result(mid, MUTATION, "corrected", "requirement", verdict, 1.0, "x", None, "why", DETAILS)


def test_a_decided_mutant_is_not_judged_again(tmp_path: Path) -> None:
    """A mutant the journal holds as killed is taken from it; the others are left to judge."""
    j = Journal(tmp_path / "j.jsonl")
    j.keep(_result("MUT-A", Verdict.killed))
    todo, kept = resumed([_obligation("MUT-A"), _obligation("MUT-B")], j)
    assert [ob.id for ob in todo] == ["MUT-B"] and kept["MUT-A"].verdict is Verdict.killed


def test_an_undecided_mutant_is_judged_again(tmp_path: Path) -> None:
    """A mutant whose judgement ended unknown is not kept: the next run asks again."""
    j = Journal(tmp_path / "j.jsonl")
    j.keep(_result("MUT-A", Verdict.unknown))
    todo, kept = resumed([_obligation("MUT-A")], j)
    assert [ob.id for ob in todo] == ["MUT-A"] and not kept


def test_a_line_cut_short_by_a_stop_is_skipped(tmp_path: Path) -> None:
    """A journal whose last line a stop cut short still gives the lines before it."""
    j = Journal(tmp_path / "j.jsonl")
    j.keep(_result("MUT-A", Verdict.survived))
    with j.path.open("a", encoding="utf-8") as f:
        f.write('{"schema_version": ')
    assert set(j.done()) == {"MUT-A"}
