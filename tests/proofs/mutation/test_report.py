"""The report's mutation section: the score per layer and every survivor with its witness."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from proofs.records import Decided, MutationDetails, MutationWitness
from proofs.report.document import Bullets, Table
from proofs.report.mutation import mutation_results, mutation_section
from proofs.results import Result, RunResults, Verdict
from spec.errors import InputError

WITNESS = MutationWitness((0.5,) * 8, 1.0, 0.0, Decided("Forward", 0.3, 0.0), Decided("Forward", 0.315, 0.0))


def _mutant(i: int, verdict: Verdict, witness: MutationWitness | None = None) -> Result:
    details = MutationDetails("tree", "tree", "cmp-op", "E", f"slip {i}", "different" if witness else "equivalent")
    return Result(f"MUT-{i}", "mutation", "corrected", "requirement", verdict, 1.0, f"tree: slip {i}", witness, "why", details)


def test_section_scores_killed_over_non_equivalent() -> None:
    """Two killed, one survivor and one equivalent mutant score 2/3, and the survivor is listed with its witness."""
    rs = [
        _mutant(0, Verdict.killed),
        _mutant(1, Verdict.killed),
        _mutant(2, Verdict.survived, WITNESS),
        _mutant(3, Verdict.equivalent),
    ]
    section = mutation_section(rs)
    assert section is not None
    table = next(b for b in section.blocks if isinstance(b, Table))
    survivors = [b for b in section.blocks if isinstance(b, Bullets)][0]
    assert table.rows[0][1] == ("2/3 (66.7%)",) and len(survivors.items) == 1
    assert WITNESS.line() in str(survivors.items[0])


def test_no_section_without_mutants() -> None:
    """A run that judged no mutant has no mutation section."""
    assert mutation_section([]) is None


def test_mutate_results_file_feeds_checks_section(tmp_path: Path) -> None:
    """A `navproof mutate --json` file read back gives its mutants, and the section names the file."""
    from proofs import __version__

    path = tmp_path / "mutate.json"
    rs = (_mutant(0, Verdict.killed), _mutant(1, Verdict.survived, WITNESS))
    path.write_text(json.dumps(RunResults(rs, {}, __version__).to_json()), encoding="utf-8")
    loaded = mutation_results(path)
    section = mutation_section(loaded, str(path))
    assert [r.id for r in loaded] == ["MUT-0", "MUT-1"] and section is not None and str(path) in str(section.blocks[0])


def test_a_results_file_without_mutants_is_refused(tmp_path: Path) -> None:
    """check --mutation on a file that holds no mutant is a usage error, not an empty section."""
    from proofs import __version__

    path = tmp_path / "check.json"
    path.write_text(json.dumps(RunResults((), {}, __version__).to_json()), encoding="utf-8")
    with pytest.raises(InputError):
        mutation_results(path)


def test_a_partial_run_is_shown_as_judged_of_total() -> None:
    """A run that judged 2 of a layer's 295 mutants shows 2/295 judged and marks its score partial."""
    details = MutationDetails("tree", "tree", "cmp-op", "E", "slip", "different", layer_mutants=295)
    rs = [
        Result(f"MUT-{i}", "mutation", "corrected", "requirement", Verdict.killed, 1.0, "slip", None, "why", details)
        for i in range(2)
    ]
    section = mutation_section(rs)
    assert section is not None
    row = next(b for b in section.blocks if isinstance(b, Table)).rows[0]
    assert (row[1], row[2]) == (("2/2 (100.0%), partial",), ("2/295",))
