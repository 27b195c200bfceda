"""Property-based tests of a black box against the command-level catalogue."""

from __future__ import annotations

from pathlib import Path

from proofs.blackbox.function import BlackBox, as_call, black_box
from proofs.blackbox.judge import black_box_properties, judge
from proofs.blackbox.properties import check_property
from proofs.results import Verdict
from spec.commands import BY_ID
from spec.params import CORRECTED
from tests.proofs.blackbox.conftest import bugged


def test_example_is_not_refuted_on_the_zone(example: BlackBox) -> None:
    """The shipped example never moves forward with an echo in the zone (tested: not_refuted, with examples)."""
    r = check_property(example, BY_ID["CMD-NO-FORWARD-IN-ZONE"], examples=150)
    assert r.verdict is Verdict.not_refuted and r.examples == 150 and r.evidence == "testing"


def test_planted_zone_bug_is_refuted_with_a_replaying_witness(tmp_path: Path) -> None:
    """A copy without the zone stop is refuted, and its witness meets the premise and moves forward again."""
    box = bugged(tmp_path, "no-zone-stop")
    r = check_property(box, BY_ID["CMD-NO-FORWARD-IN-ZONE"], examples=300)
    assert r.verdict is Verdict.refuted and r.witness is not None and r.witness.replayed
    call = as_call(r.witness.readings, r.witness.goal, r.witness.pose)
    forbid = BY_ID["CMD-NO-FORWARD-IN-ZONE"].forbids[0]
    assert judge(box.params, forbid, call, box.command(call)).violated


def test_exception_on_some_input_is_refuted_with_that_input() -> None:
    """A function that raises on a reading of 0 is refuted, the witness holding an input that raises."""

    def fragile(readings: tuple[float, ...], goal: object, pose: object) -> tuple[float, float]:
        return min(0.3, 0.1 / min(readings)), 0.0

    box = black_box(fragile, CORRECTED)
    r = check_property(box, BY_ID["CMD-BOUNDED"], examples=300)
    assert r.verdict is Verdict.refuted and r.witness is not None and "ZeroDivisionError" in r.witness.problem
    assert min(r.witness.readings) == 0.0


def test_malformed_return_on_some_input_is_refuted() -> None:
    """A function returning None for a NaN reading is refuted with a 'not a pair' witness."""

    def sloppy(readings: tuple[float, ...], goal: object, pose: object) -> tuple[float, float] | None:
        return None if any(x != x for x in readings) else (0.0, 0.0)

    r = check_property(black_box(sloppy, CORRECTED), BY_ID["CMD-INVALID-STOP"], examples=300)
    assert r.verdict is Verdict.refuted and r.witness is not None and "not a pair" in r.witness.problem


def test_pause_property_does_not_apply() -> None:
    """CMD-PAUSE-STOP (about the supervisor's Pause state) is not among a black box's properties."""
    ids = {p.id for p in black_box_properties()}
    assert "CMD-PAUSE-STOP" not in ids and "CMD-BOUNDED" in ids
