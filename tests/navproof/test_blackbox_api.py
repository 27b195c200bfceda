"""``navproof.check_function``: a black-box function in, a report keeping proof apart from testing out."""

from __future__ import annotations

import navproof
from proofs.results import Verdict


def cautious(readings: tuple[float, ...], goal: tuple[float, float], pose: tuple[float, float, float]) -> tuple[float, float]:
    """Never moves: every command-level property holds."""
    return 0.0, 0.0


def test_check_function_proves_what_it_can() -> None:
    """A function that always stops is proved where the symbolic mode asks, not refuted elsewhere."""
    report = navproof.check_function(cautious, examples=20, episodes=0)
    verdicts = {r.id: (r.verdict, r.evidence) for r in report.results}
    assert verdicts["CMD-BOUNDED"] == (Verdict.proved, "proof")
    assert all(v in (Verdict.proved, Verdict.not_refuted) for v, _ in verdicts.values()) and report.exit_code == 0
