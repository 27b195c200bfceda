"""The property catalogue as data: complete, unambiguous, and applicable to every variant."""

from __future__ import annotations

from spec.params import RANGES
from spec.properties import BY_ID, CATALOGUE, PARAMETRIC_BOX, properties_for
from spec.supervisor import VARIANTS

REQUIRED = {
    "SUP-PAUSE-ZONE",
    "SUP-PAUSE-GOAL",
    "SUP-TOTAL",
    "SUP-BRANCH-COVERAGE",
    "SUP-FORWARD-CLEAR",
    "SUP-NO-TURN-INTO-BLOCKED",
    "SUP-MIRROR",
    "SUP-PARAMETRIC",
    "SUP-FLOAT-NAN",
    *(f"SUP-REACH-{s}" for s in ("PAUSE", "FORWARD", "TURNLEFT", "TURNRIGHT", "BACKWARD")),
}


def test_ids_are_unique_and_complete() -> None:
    """Every id appears once, and the issue's required properties are all there."""
    ids = [p.id for p in CATALOGUE]
    assert len(ids) == len(set(ids)) and REQUIRED <= set(ids)


def test_every_variant_gets_the_whole_catalogue() -> None:
    """Each variant is checked against every property, so the verdict matrix has no holes."""
    assert all(properties_for(v) == list(CATALOGUE) for v in VARIANTS)


def test_parametric_lifts_safety_properties_only() -> None:
    """SUP-PARAMETRIC quantifies the parameters of ``never`` properties stated over valid sonar readings."""
    for pid in BY_ID["SUP-PARAMETRIC"].lifts:
        assert BY_ID[pid].kind == "never" and BY_ID[pid].domain == "sonar" and "real" in BY_ID[pid].semantics


def test_parametric_box_is_what_the_loader_accepts() -> None:
    """The parameter ranges of SUP-PARAMETRIC are exactly the ranges a parameter file may set."""
    assert all(PARAMETRIC_BOX[k] == RANGES[k] for k in PARAMETRIC_BOX)


def test_statements_are_sentences() -> None:
    """Every statement is one sentence-like line a safety engineer can sign (ends with a full stop)."""
    assert all(p.statement.endswith(".") and "\n" not in p.statement for p in CATALOGUE)
