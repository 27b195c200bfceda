"""The report's mutation section: the score per layer and every survivor with its witness."""

from __future__ import annotations

from proofs.records import Decided, MutationDetails, MutationWitness
from proofs.report.document import Bullets, Table
from proofs.report.mutation import mutation_section
from proofs.results import Result, Verdict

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
