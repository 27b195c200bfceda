"""Accepted findings: they excuse a named refuted requirement, go stale loudly, and reject bad files."""

from __future__ import annotations

from pathlib import Path

import pytest

from proofs.results import Verdict
from proofs.run.acceptance import Acceptance, acceptances_from_dict, judge, load_acceptances
from spec.errors import InputError
from tests.proofs.report.conftest import result

DEADLOCK = Acceptance("SIM-NO-DEADLOCK", "corrected", "liveness is out of scope by design")


def test_refuted_requirement_fails_without_acceptance() -> None:
    """Without acceptances every refuted requirement fails the run."""
    j = judge([result("SIM-NO-DEADLOCK", Verdict.refuted, kind="fuzz")], ())
    assert j.exit_code == 1 and len(j.failing) == 1


def test_accepted_finding_does_not_fail() -> None:
    """An acceptance naming a refuted requirement moves it to accepted and the run passes."""
    r = result("SIM-NO-DEADLOCK", Verdict.refuted, kind="fuzz")
    j = judge([r], (DEADLOCK,))
    assert j.exit_code == 0 and j.acceptance_for(r) is DEADLOCK and not j.failing


def test_acceptance_of_a_passing_obligation_is_stale() -> None:
    """An acceptance whose obligation ran and is no longer refuted is stale and fails the run."""
    j = judge([result("SIM-NO-DEADLOCK", Verdict.not_refuted, kind="fuzz")], (DEADLOCK,))
    assert j.exit_code == 1 and j.stale[0][0] is DEADLOCK


def test_acceptance_for_another_configuration_is_not_applicable() -> None:
    """An acceptance for an obligation this run did not include neither matches nor fails."""
    j = judge([result("SIM-NO-DEADLOCK", Verdict.refuted, kind="fuzz", variant="printed", role="audit")], (DEADLOCK,))
    assert j.exit_code == 0 and j.not_applicable == (DEADLOCK,)


def test_acceptance_does_not_excuse_other_variant() -> None:
    """Accepting a finding for corrected leaves the same finding of another required variant failing."""
    j = judge([result("SIM-NO-DEADLOCK", Verdict.refuted, kind="fuzz", variant="prose")], (DEADLOCK,))
    assert j.exit_code == 1 and len(j.failing) == 1


def test_unknown_is_never_excused() -> None:
    """An acceptance does not cover an unknown verdict: the run fails (and the acceptance is stale)."""
    j = judge([result("SUP-TOTAL", Verdict.unknown)], (Acceptance("SUP-TOTAL", "corrected", "why"),))
    assert j.exit_code == 1 and len(j.failing) == 1


def test_audit_findings_never_fail() -> None:
    """A refuted audit is reported but does not fail the run."""
    assert judge([result(verdict=Verdict.refuted, variant="printed", role="audit")], ()).exit_code == 0


def test_file_round_trip(tmp_path: Path) -> None:
    """A well-formed file loads into acceptances with their reasons."""
    f = tmp_path / "a.toml"
    f.write_text('[[accept]]\nid = "SIM-NO-DEADLOCK-CONE"\nvariant = "corrected"\nreason = "by design"\n')
    (a,) = load_acceptances(f)
    assert (a.id, a.variant, a.reason) == ("SIM-NO-DEADLOCK-CONE", "corrected", "by design")


@pytest.mark.parametrize(
    "data",
    [
        {"accept": [{"id": "X", "variant": "corrected"}]},
        {"accept": [{"id": "X", "variant": "corrected", "reason": "  "}]},
        {"accept": [{"id": "X", "variant": "corrected", "reason": "r", "colour": "red"}]},
        {"accept": [{"id": "X", "variant": "bogus", "reason": "r"}]},
        {"accept": [{"id": "X", "variant": "corrected", "reason": 3}]},
        {"accept": [{"id": "X", "variant": "corrected", "reason": "r"}, {"id": "X", "variant": "corrected", "reason": "s"}]},
        {"accept": {"id": "X"}},
        {"accepted": []},
    ],
)
def test_malformed_entries_are_input_errors(data: dict) -> None:
    """Missing or empty reasons, unknown keys, bad variants, duplicates and wrong shapes are rejected."""
    with pytest.raises(InputError):
        acceptances_from_dict(data)


def test_unreadable_or_invalid_toml_is_input_error(tmp_path: Path) -> None:
    """A missing file and a file that is not TOML are input errors."""
    bad = tmp_path / "bad.toml"
    bad.write_text("[[accept]\n")
    for path in (tmp_path / "missing.toml", bad):
        with pytest.raises(InputError):
            load_acceptances(path)
