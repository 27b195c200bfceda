"""The report's experiment section shows the distribution and the constraint checks."""

from __future__ import annotations

from proofs.fuzz.paper import run_paper_experiment
from proofs.report.document import Table
from proofs.report.experiment import experiment_section
from proofs.results import Result
from spec.configs import CONFIGS
from tests.proofs.report.conftest import evidence


def test_experiment_section_has_a_row_per_reading_and_the_checks() -> None:
    """One world: the distribution table has a row per v_max reading, and the shipped world's checks are shown."""
    out = run_paper_experiment(CONFIGS["corrected"], worlds=1)
    r = Result(
        "SIM-PAPER-EXPERIMENT", "sim", "corrected", "requirement", out.verdict, 0.0, "", out.witness, out.message, out.details
    )
    section = experiment_section(evidence([r]), lambda sims: [])
    tables = {b.caption: b for b in section.blocks if isinstance(b, Table)}
    dist = next(t for c, t in tables.items() if c.startswith("Section 4 as a distribution"))
    assert len(dist.rows) == 3 and any(c.startswith("The shipped world") for c in tables)
