"""Accepted findings: they excuse a refuted requirement only by its finding's signature, go stale
loudly, refuse proof obligations and unknown ids, and reject bad files with one-line errors."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import pytest

from proofs.records import Overall, SeedRun, SeedStability, Signature
from proofs.results import Verdict
from proofs.run.acceptance import Acceptance, acceptances_from_dict, check_catalogue, judge, load_acceptances, signature
from spec.errors import InputError
from tests.proofs.report.conftest import WITNESS, fuzz_details, result

SIG = Signature("SIM-NO-COLLISION", "corrected", "ray", "collision", state="Forward", obstacle="circle", sector="gap 3-4")
COLLISION = Acceptance(SIG, "a sensing limit", "accept.toml: accept[0]")


def finding(witness_changes: dict | None = None, **kw: object) -> object:
    """A refuted campaign of corrected whose witness matches SIG unless ``witness_changes`` say otherwise."""
    w = replace(WITNESS["fuzz"], **(witness_changes or {}))
    return result("SIM-NO-COLLISION", Verdict.refuted, kind="fuzz", witness=w, details=fuzz_details(), **kw)  # type: ignore[arg-type]


ENTRY = {
    "id": "SIM-NO-COLLISION-RAY",
    "variant": "corrected",
    "sonar": "ray",
    "failure": "collision",
    "state": "Forward",
    "obstacle": "circle",
    "sector": "gap 3-4",
    "reason": "r",
}


def test_signature_of_a_collision_names_state_obstacle_type_and_sector() -> None:
    """A collision's signature is its sonar, the state at contact, the obstacle's type and the sector it came through."""
    assert signature(finding()) == SIG  # type: ignore[arg-type]


def test_signature_of_a_deadlock_names_its_rule() -> None:
    """A no-progress deadlock's signature names the rule and not the state it happened to end in."""
    r = finding({"outcome": "deadlock", "obstacle": "", "reason": "no progress: best rho 2 m", "state": "Backward"})
    assert signature(r) == Signature("SIM-NO-COLLISION", "corrected", "ray", "deadlock", deadlock="no_progress")  # type: ignore[arg-type]


def test_refuted_requirement_fails_without_acceptance() -> None:
    """Without acceptances every refuted requirement fails the run."""
    j = judge([finding()], ())  # type: ignore[list-item]
    assert j.overall.verdict is Overall.failed and j.exit_code == 1


def test_accepted_finding_gives_pass_with_accepted_risks() -> None:
    """An acceptance naming the finding's signature excuses it: PASS WITH ACCEPTED RISKS, exit 0."""
    r = finding()
    j = judge([r], (COLLISION,))  # type: ignore[list-item]
    assert (j.overall.verdict, j.exit_code, j.acceptance_for(r)) == (Overall.accepted_risks, 0, COLLISION)  # type: ignore[arg-type]


def test_finding_of_a_new_class_fails_although_its_id_is_accepted() -> None:
    """A collision with another obstacle type than the accepted one fails the run."""
    j = judge([finding({"obstacle": "0:segment"})], (COLLISION,))  # type: ignore[list-item]
    assert j.overall.verdict is Overall.failed and len(j.mismatched) == 1 and not j.accepted


def test_collision_through_another_sector_is_a_new_class() -> None:
    """A collision through another sonar sector than the accepted one fails the run."""
    j = judge([finding({"sector": "gap 2-3"})], (COLLISION,))  # type: ignore[list-item]
    assert j.overall.verdict is Overall.failed and len(j.mismatched) == 1


def test_sector_gap_admits_every_gap_and_no_beam() -> None:
    """An acceptance naming sector "gap" admits a collision through any gap and none inside a beam."""
    any_gap = Acceptance(replace(SIG, sector="gap"), "a sensing limit")
    got = [judge([finding({"sector": s})], (any_gap,)).overall.verdict for s in ("gap 0-1", "gap 6-7", "beam 3")]  # type: ignore[list-item]
    assert got == [Overall.accepted_risks, Overall.accepted_risks, Overall.failed]


def test_accept_file_rejects_overlapping_classes() -> None:
    """Accepting "gap" and "gap 3-4" for one finding class is a one-line input error."""
    with pytest.raises(InputError, match="accepted twice"):
        acceptances_from_dict({"format_version": 2, "accept": [ENTRY, ENTRY | {"sector": "gap"}]})


def test_accept_file_rejects_a_malformed_sector() -> None:
    """A sector that is not 'beam K', 'gap I-J' or 'outside' is a one-line input error naming the field."""
    with pytest.raises(InputError, match=r"accept\[0\]\.sector='between 3 and 4'"):
        acceptances_from_dict({"format_version": 2, "accept": [ENTRY | {"sector": "between 3 and 4"}]})


def test_an_obligation_may_accept_several_classes() -> None:
    """With two classes accepted for one obligation, a finding of either is accepted and the other acceptance is unobserved."""
    wall = Acceptance(replace(SIG, obstacle="segment"), "a wall end between beams", "accept.toml: accept[1]")
    r = finding({"obstacle": "0:segment"})
    j = judge([r], (COLLISION, wall))  # type: ignore[list-item]
    statuses = [a.status for a in j.record.acceptances]
    assert (j.overall.verdict, j.acceptance_for(r), statuses) == (Overall.accepted_risks, wall, ["unobserved", "matched"])  # type: ignore[arg-type]


def test_new_class_is_recorded_with_why() -> None:
    """The finding record of a new class names no acceptance and says what differs."""
    j = judge([finding({"state": "TurnLeft"})], (COLLISION,))  # type: ignore[list-item]
    (f,) = j.record.findings
    assert f.accepted_by == "" and "new class" in f.mismatch and "state=TurnLeft" in f.mismatch


def test_records_carry_acceptance_reason_and_status() -> None:
    """results.json's acceptance record keeps the reason and says the acceptance matched."""
    j = judge([finding()], (COLLISION,))  # type: ignore[list-item]
    (a,) = j.record.acceptances
    assert (a.reason, a.status, j.record.findings[0].accepted_by) == ("a sensing limit", "matched", COLLISION.where)


def test_strict_fails_accepted_risks() -> None:
    """With strict, an accepted risk fails the run."""
    j = judge([finding()], (COLLISION,), strict=True)  # type: ignore[list-item]
    assert (j.overall.verdict, j.exit_code) == (Overall.failed, 1)


def test_all_proved_is_pass() -> None:
    """A run whose requirements are proved or not refuted is PASS and counts the not_refuted ones."""
    j = judge([result(), result("SIM-NO-COLLISION", Verdict.not_refuted, kind="fuzz")], ())
    assert (j.overall.verdict, j.overall.proved, j.overall.not_refuted) == (Overall.passed, 1, 1)


def test_run_without_requirements_is_not_a_pass() -> None:
    """A run that selects only audits is NO REQUIREMENTS with exit 1."""
    j = judge([result("EQ-3", Verdict.proved, kind="symbolic", role="audit", variant=None)], ())
    assert (j.overall.verdict, j.exit_code) == (Overall.empty, 1)


def test_risks_are_tallied_by_failure_and_sonar() -> None:
    """The overall verdict counts accepted risks per failure class with their sonar models."""
    j = judge([finding()], (COLLISION,))  # type: ignore[list-item]
    assert j.overall.risk_line() == "1 collision (ray)"


def test_acceptance_of_a_passing_obligation_is_stale() -> None:
    """An acceptance whose deterministic run (sim) ran and is no longer refuted is stale and fails the run."""
    j = judge([result("SIM-NO-COLLISION", Verdict.not_refuted, kind="sim")], (COLLISION,))
    assert j.exit_code == 1 and j.stale[0][0] is COLLISION


def test_acceptance_of_a_search_that_found_nothing_is_unobserved() -> None:
    """A campaign that found nothing at its budget leaves its acceptance unobserved, not stale."""
    j = judge([result("SIM-NO-COLLISION", Verdict.not_refuted, kind="fuzz")], (COLLISION,))
    assert (j.exit_code, j.stale, [a.status for a in j.record.acceptances]) == (0, (), ["unobserved"])


def test_acceptance_for_another_configuration_is_not_applicable() -> None:
    """An acceptance for an obligation this run did not include neither matches nor fails."""
    j = judge([finding(variant="printed", role="audit")], (COLLISION,))  # type: ignore[list-item]
    assert j.not_applicable == (COLLISION,)


def test_acceptance_does_not_excuse_other_variant() -> None:
    """Accepting a finding for corrected leaves the same finding of another required variant failing."""
    j = judge([finding(variant="prose")], (COLLISION,))  # type: ignore[list-item]
    assert j.exit_code == 1 and len(j.failing) == 1


def test_audit_findings_never_fail() -> None:
    """A refuted audit is reported but does not fail the run."""
    assert judge([result(verdict=Verdict.refuted, variant="printed", role="audit"), result()], ()).exit_code == 0


def test_accepting_an_smt_property_is_refused() -> None:
    """Naming a SUP-* (smt) obligation in an acceptance is an input error."""
    a = Acceptance(replace(SIG, id="SUP-MIRROR"), "r", "accept.toml: accept[0]")
    with pytest.raises(InputError, match="smt property cannot be accepted"):
        check_catalogue((a,), {"SUP-MIRROR": "smt"})


def test_acceptance_of_an_unknown_id_is_refused() -> None:
    """An acceptance id no obligation of the catalogue has is an input error."""
    with pytest.raises(InputError, match="no obligation of the catalogue"):
        check_catalogue((COLLISION,), {"SIM-NO-DEADLOCK": "fuzz"})


def test_file_round_trip(tmp_path: Path) -> None:
    """A well-formed format-2 file loads into acceptances with their signatures and reasons."""
    f = tmp_path / "a.toml"
    f.write_text("format_version = 2\n[[accept]]\n" + "".join(f"{k} = {v!r}\n".replace("'", '"') for k, v in ENTRY.items()))
    (a,) = load_acceptances(f)
    assert (a.signature, a.reason) == (replace(SIG, id="SIM-NO-COLLISION-RAY"), "r")


def test_shipped_file_loads() -> None:
    """The repository's navproof-accept.toml is a valid format-2 file."""
    assert load_acceptances(Path(__file__).parents[3] / "navproof-accept.toml")


def test_shipped_reasons_make_no_cone_claim() -> None:
    """No shipped reason claims what the cone model finds (the tool can check that, and it is false at seed 1)."""
    assert not any("cone model finds" in a.reason for a in load_acceptances(Path(__file__).parents[3] / "navproof-accept.toml"))


@pytest.mark.parametrize(
    "data",
    [
        {"accept": [ENTRY]},
        {"format_version": 1, "accept": [ENTRY]},
        {"format_version": True, "accept": [ENTRY]},
        {"format_version": 2, "accept": [{k: v for k, v in ENTRY.items() if k != "reason"}]},
        {"format_version": 2, "accept": [{k: v for k, v in ENTRY.items() if k != "obstacle"}]},
        {"format_version": 2, "accept": [{**ENTRY, "reason": "  "}]},
        {"format_version": 2, "accept": [{**ENTRY, "colour": "red"}]},
        {"format_version": 2, "accept": [{**ENTRY, "variant": "bogus"}]},
        {"format_version": 2, "accept": [{**ENTRY, "sonar": "lidar"}]},
        {"format_version": 2, "accept": [{**ENTRY, "failure": "crash"}]},
        {"format_version": 2, "accept": [{**ENTRY, "deadlock": "stall"}]},
        {"format_version": 2, "accept": [{**ENTRY, "failure": "deadlock", "deadlock": "stall"}]},
        {"format_version": 2, "accept": [{**ENTRY, "reason": 3}]},
        {"format_version": 2, "accept": [ENTRY, ENTRY]},
        {"format_version": 2, "accept": {"id": "X"}},
        {"format_version": 2, "accepted": []},
    ],
)
def test_malformed_entries_are_one_line_input_errors(data: dict) -> None:
    """Bad versions, missing, empty or unknown keys and values, misshapen signatures, duplicates: one-line errors."""
    with pytest.raises(InputError) as exc:
        acceptances_from_dict(data)
    assert "\n" not in str(exc.value)


def test_unreadable_or_invalid_toml_is_input_error(tmp_path: Path) -> None:
    """A missing file and a file that is not TOML are input errors."""
    bad = tmp_path / "bad.toml"
    bad.write_text("[[accept]\n")
    for path in (tmp_path / "missing.toml", bad):
        with pytest.raises(InputError):
            load_acceptances(path)


def test_top_line_names_a_seed_dependent_requirement() -> None:
    """A requirement refuted at only some seeds is named, with its rate, in the overall verdict's line."""
    runs = (SeedRun(0, Verdict.refuted, 3), SeedRun(1, Verdict.not_refuted, 40))
    details = replace(fuzz_details(), stability=SeedStability.of(40, runs))
    r = result("SIM-NO-COLLISION", Verdict.refuted, kind="fuzz", witness=WITNESS["fuzz"], details=details)
    line = judge([r], (COLLISION,)).overall.line()  # type: ignore[list-item]
    assert "seed-dependent: SIM-NO-COLLISION (corrected) refuted at 1/2 seeds" in line
