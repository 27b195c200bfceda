"""Section 4's constraints as data: sources, bases and the readings of v_max."""

from __future__ import annotations

from pathlib import Path

import pytest

from spec import paper

PAPER_TEXT = Path("/work/shared/paper") / paper.PAPER_FILE


def test_constraint_ids_are_unique() -> None:
    """No two constraints share an id."""
    assert len({c.id for c in paper.CONSTRAINTS}) == len(paper.CONSTRAINTS)


def test_every_constraint_has_a_source_and_a_known_basis() -> None:
    """Each constraint cites at least one paper line and says whether it is stated, derived, a reading or an estimate."""
    assert all(c.sources and c.basis in ("stated", "derived", "reading", "estimate") for c in paper.CONSTRAINTS)


@pytest.mark.skipif(not PAPER_TEXT.is_file(), reason="the paper's OCR text is not in the repository")
def test_every_quote_is_on_its_line() -> None:
    """Each source's quote occurs on the line of the paper text it names."""
    lines = PAPER_TEXT.read_text(encoding="utf-8").split("\n")
    missing = [(c.id, s.line) for c in paper.CONSTRAINTS for s in c.sources if s.quote not in lines[s.line - 1]]
    assert missing == []


def test_v_max_readings_name_whose_value_each_is() -> None:
    """0.523 and 0.5 m/s are labelled readings of the paper's lost value, 0.3 m/s navproof's own choice."""
    by_value = {r.v_max_mps: r for r in paper.V_MAX_READINGS}
    assert by_value[0.523].paper and by_value[0.5].paper and not by_value[0.3].paper
    assert "navproof" in by_value[0.3].label and all("paper" in by_value[v].label for v in (0.523, 0.5))


def test_straight_mean_speed() -> None:
    """The straight distance from A to the paper's final position over 72 s is about 0.0901 m/s."""
    assert paper.STRAIGHT_MEAN_SPEED_MPS == pytest.approx(6.4886 / 72.0, abs=1e-5)
