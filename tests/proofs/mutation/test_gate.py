"""The mutation gate: a layer's score against the threshold, and the recorded kills against this run's verdicts."""

from __future__ import annotations

from pathlib import Path

import pytest

from proofs.mutation.gate import gate, record
from proofs.records import MutationDetails, OracleVerdict
from proofs.results import Result, Verdict
from spec.errors import InputError


def _mutant(i: int, verdict: Verdict, layer: str = "tree", total: int = 100, by: str = "smt") -> Result:
    kills = (OracleVerdict("SUP-X", "corrected", by, Verdict.proved, Verdict.refuted, "w"),) if verdict is Verdict.killed else ()
    details = MutationDetails(layer, layer, "cmp-op", "E", f"slip {i}", "different", kills=kills, layer_mutants=total)
    return Result(f"MUT-{i}", "mutation", "corrected", "requirement", verdict, 1.0, f"slip {i}", None, "why", details)


def _run(survivors: int, total: int = 100) -> list[Result]:
    return [_mutant(i, Verdict.survived if i < survivors else Verdict.killed, total=total) for i in range(total)]


def test_an_unrecorded_layer_at_the_target_passes(tmp_path: Path) -> None:
    """Two survivors in 100 mutants (98%) pass a gate with no record: the issue's target holds."""
    assert gate(_run(2), "corrected", tmp_path / "killed.json").exit_code == 0


def test_an_unrecorded_layer_under_the_target_fails(tmp_path: Path) -> None:
    """Three survivors in 100 mutants (97%) fail a gate with no record and name the layer."""
    g = gate(_run(3), "corrected", tmp_path / "killed.json")
    assert (g.exit_code, g.below) == (1, (("tree", 0.98),))


def test_the_recorded_floor_is_the_recorded_score_rounded_down(tmp_path: Path) -> None:
    """A recorded run scoring 96.5% sets a 96% floor: 96% passes, 95% fails."""
    path = tmp_path / "killed.json"
    record(_run(7, 200), "corrected", path)
    assert (gate(_run(4), "corrected", path).exit_code, gate(_run(5), "corrected", path).below) == (0, (("tree", 0.96),))


def test_a_recorded_kill_that_survives_fails_above_the_floor(tmp_path: Path) -> None:
    """A mutant the recorded run killed that survives now fails the gate though the layer scores 99%."""
    path = tmp_path / "killed.json"
    record(_run(1), "corrected", path)
    g = gate([_mutant(0, Verdict.killed), _mutant(1, Verdict.survived), *_run(0)[2:]], "corrected", path)
    assert (g.exit_code, g.lost, g.below) == (1, ("MUT-1",), ())


def test_a_record_never_lowers_the_floor(tmp_path: Path) -> None:
    """Recording a 90% run after a 99% one keeps the 99% floor (lowering it is a deliberate edit)."""
    path = tmp_path / "killed.json"
    record(_run(1), "corrected", path)
    record(_run(10), "corrected", path)
    assert gate(_run(1), "corrected", path).exit_code == 0 and gate(_run(2), "corrected", path).below == (("tree", 0.99),)


def test_an_undecided_recorded_kill_fails(tmp_path: Path) -> None:
    """A recorded kill left unknown now is lost too: an unknown is never a pass."""
    path = tmp_path / "killed.json"
    record(_run(0), "corrected", path)
    rs = [_mutant(0, Verdict.unknown), *_run(0)[1:]]
    assert gate(rs, "corrected", path).lost == ("MUT-0",)


def test_only_a_full_layer_is_recorded(tmp_path: Path) -> None:
    """Recording the kills of 10 of a layer's 100 mutants is refused."""
    with pytest.raises(InputError, match="10 of 100"):
        record(_run(0)[:10], "corrected", tmp_path / "killed.json")


def test_the_simulator_layer_is_not_held_to_the_threshold(tmp_path: Path) -> None:
    """One survivor of three simulator mutants does not fail the gate (only its recorded kills would)."""
    rs = [_mutant(i, Verdict.survived if i == 0 else Verdict.killed, "sim", 3) for i in range(3)]
    assert gate(rs, "corrected", tmp_path / "killed.json").exit_code == 0


def test_a_kill_by_a_search_is_not_recorded(tmp_path: Path) -> None:
    """A mutant killed by a falsification campaign (a CPU-time budget) is left out of the recorded kills."""
    path = tmp_path / "killed.json"
    record([_mutant(0, Verdict.killed, by="fuzz"), *_run(0)[1:]], "corrected", path)
    assert "MUT-0" not in path.read_text() and "MUT-1" in path.read_text()
