"""Result objects: typed records round-trip through results.json and its shipped schema, exit codes
follow roles, JUnit marks failing requirements, tables say when a pass was only sampled."""

from __future__ import annotations

import json
import math
import xml.etree.ElementTree as ET

import pytest

from proofs.records import (
    Behaviour,
    Coordinate,
    Erratum,
    Formula,
    Inputs,
    NodeCoverage,
    Point,
    Sampling,
    SmtDetails,
    SmtWitness,
    Span,
    Step,
    SymbolicDetails,
)
from proofs.render.junit import junit_xml
from proofs.render.table import closing_lines, judged_summary_line, results_table, summary_line, verdict_matrix
from proofs.results import Result, RunResults, Verdict
from proofs.run.acceptance import Acceptance, Judgement, judge, signature
from proofs.schema import SCHEMA_VERSION, encode, results_schema, shipped_schema, validation_errors
from spec.errors import InputError
from tests.proofs.report.conftest import WITNESS, fuzz_details, sim_details

WITNESS_NAN = SmtWitness(Inputs((0.1, math.nan), math.inf), Behaviour("Forward", "EET", claim="c"), "double")


def _r(verdict: Verdict, role: str = "requirement", kind: str = "smt", variant: str = "corrected") -> Result:
    witness = WITNESS_NAN if verdict is Verdict.refuted else None
    return Result("SUP-X", kind, variant, role, verdict, 0.5, "a claim", witness)


def _every_record() -> tuple[Result, ...]:
    """One result of each kind with its richest witness and details."""
    erratum = Erratum(
        "4", (Formula("x**2", "<msup><mi>x</mi><mn>2</mn></msup>"),), "off", Point.of({"x_m": 1.0}), (Formula("see", prose=True),)
    )
    symbolic = SymbolicDetails(
        (Step("a", Verdict.refuted, Point.of({"x_m": -math.inf})), Step("b", Verdict.proved)),
        erratum,
        Sampling(1000, (Span("x_m", 0.0, 1.0, 2),)),
        Point.of({"zone_m": 0.4, "note": "text", "holds": True, "pair": [1.0, "nan"], "nested": {"k_rad": 2.0}}),
    )
    smt = SmtDetails(2, ("real", "double"), (NodeCoverage("", True, witness=Inputs((0.5,) * 8, 0.0)), NodeCoverage("E", None)))
    return (
        Result("EQ-4", "symbolic", None, "audit", Verdict.refuted, 1.0, "s", WITNESS["symbolic"], "m", symbolic),
        Result("SUP-Y", "smt", "printed", "audit", Verdict.refuted, 1.0, "s", WITNESS_NAN, "m", smt),
        Result("SIM-Z", "fuzz", "corrected", "requirement", Verdict.refuted, 1.0, "s", WITNESS["fuzz"], "m", fuzz_details()),
        Result("SIM-P", "sim", "corrected", "requirement", Verdict.refuted, 1.0, "s", WITNESS["sim"], "m", sim_details("d")),
    )


def test_every_record_round_trips_through_json() -> None:
    """Each kind's witness and details read back from results.json as the same typed objects (nan as text)."""
    rs = _every_record()
    back = RunResults.from_json(json.loads(RunResults(rs, {"p": 1}, "0.1.0").dumps()))
    assert [(type(r.witness), type(r.details)) for r in back.results] == [(type(r.witness), type(r.details)) for r in rs]
    assert [encode(r) for r in back.results] == [encode(r) for r in rs]


def test_records_without_nan_round_trip_equal() -> None:
    """Records without NaN read back equal, field for field."""
    rs = tuple(r for r in _every_record() if r.kind in ("fuzz", "sim"))
    assert RunResults.from_json(json.loads(RunResults(rs, {}, "0.1.0").dumps())).results == rs


def test_shipped_schema_is_the_derived_one() -> None:
    """proofs/results.schema.json is exactly the schema the record classes give (regenerate with python -m proofs.schema)."""
    assert shipped_schema() == results_schema()


def test_document_names_its_schema_version_and_validates() -> None:
    """A written document carries schema_version and validates against the shipped schema."""
    doc = json.loads(RunResults(_every_record(), {}, "0.1.0").dumps())
    assert doc["schema_version"] == SCHEMA_VERSION and validation_errors(doc) == []


def test_schema_rejects_a_witness_of_another_kind() -> None:
    """An smt result with a falsification witness breaks the schema, and the loader names the field."""
    doc = json.loads(RunResults(_every_record(), {}, "0.1.0").dumps())
    doc["obligations"][1]["witness"] = doc["obligations"][2]["witness"]
    assert validation_errors(doc)
    with pytest.raises(InputError, match="witness"):
        RunResults.from_json(doc)


def test_schema_rejects_a_refutation_without_witness() -> None:
    """A refuted obligation whose witness is null breaks the schema."""
    doc = json.loads(RunResults((_r(Verdict.refuted),), {}, "0.1.0").dumps())
    doc["obligations"][0]["witness"] = None
    assert validation_errors(doc)


def test_loader_refuses_another_schema_version() -> None:
    """A document of another schema version is an input error naming the version."""
    doc = json.loads(RunResults((), {}, "0.1.0").dumps())
    doc["schema_version"] = SCHEMA_VERSION + 1
    with pytest.raises(InputError, match="schema_version"):
        RunResults.from_json(doc)


def test_non_finite_witness_values_are_valid_json() -> None:
    """NaN and infinity in a witness are written as strings, so the file is strict JSON."""
    text = RunResults((_r(Verdict.refuted),), {}, "0.1.0").dumps()
    assert json.loads(text)["obligations"][0]["witness"]["inputs"]["ranges_m"][1] == "nan"


def test_point_flattens_nested_values() -> None:
    """A point made from nested tables names each value by its path."""
    p = Point.of({"a": {"b_m": 1, "c": [{"d": 2.0}]}, "e": None})
    assert p.coordinates == (Coordinate("a.b_m", 1.0), Coordinate("a.c[0].d", 2.0), Coordinate("e", "none"))


@pytest.mark.parametrize(
    ("verdict", "code"), [(Verdict.proved, 0), (Verdict.refuted, 1), (Verdict.unknown, 1), (Verdict.error, 1)]
)
def test_requirement_verdict_sets_exit_code(verdict: Verdict, code: int) -> None:
    """Only a proved requirement lets the run exit 0; unknown is never a pass."""
    assert RunResults((_r(verdict),), {}, "x").exit_code == code


def test_refuted_audit_does_not_fail_the_run() -> None:
    """A refuted audit is reported but leaves the exit code at 0."""
    assert RunResults((_r(Verdict.refuted, "audit"), _r(Verdict.proved)), {}, "x").exit_code == 0


def test_not_refuted_fuzz_passes_but_is_not_proved() -> None:
    """A search that found nothing passes the run and is still not a proof."""
    r = _r(Verdict.not_refuted, kind="fuzz")
    assert r.passes and r.verdict is not Verdict.proved


def test_smt_cannot_merely_not_refute() -> None:
    """A z3 obligation is proved, refuted, unknown or error: not_refuted is refused."""
    with pytest.raises(AssertionError):
        _r(Verdict.not_refuted, kind="smt")


def test_sampled_result_is_shown_as_sampled() -> None:
    """A symbolic result decided on samples shows 'not_refuted (sampled)' in the table and matrix, never proved."""
    details = SymbolicDetails(sampling=Sampling(1200, (Span("d_m", 0.0, 5.0),)))
    r = Result("IMPL-EQ-5", "symbolic", "corrected", "requirement", Verdict.not_refuted, 0.1, "s", None, "m", details)
    assert r.passes and "not_refuted (sampled)" in results_table([r]) and "proved" not in results_table([r]).replace("not_", "")
    assert "not_refuted (sampled)" in verdict_matrix([r])


def test_missing_field_is_named() -> None:
    """Reading an obligation with a missing field names it."""
    doc = json.loads(RunResults((_r(Verdict.proved),), {}, "0.1.0").dumps())
    del doc["obligations"][0]["kind"]
    with pytest.raises(InputError, match="kind"):
        RunResults.from_json(doc)


def test_junit_marks_failing_requirements_only() -> None:
    """JUnit fails the refuted requirement's case (and the verdict case), never a refuted audit's."""
    root = ET.fromstring(junit_xml([_r(Verdict.refuted), _r(Verdict.refuted, "audit", variant="printed")]))
    failed = [c.get("name") for c in root.iter("testcase") if c.find("failure") is not None]
    assert failed == ["overall", _r(Verdict.refuted).id]


def test_table_and_matrix_show_every_verdict() -> None:
    """The table lists each result and the matrix has a column per variant."""
    rs = [_r(Verdict.proved), _r(Verdict.refuted, "audit", variant="printed")]
    assert "refuted" in results_table(rs) and verdict_matrix(rs).splitlines()[0].split()[1:] == ["printed", "corrected"]


def test_summary_lines_count_verdicts_and_judged_failures() -> None:
    """The summary counts each verdict; the judged one counts failing requirements after acceptances."""
    rs = [_r(Verdict.proved), _r(Verdict.refuted)]
    assert summary_line(rs) == "2 obligations: 1 proved, 1 refuted; 1 failing requirement(s)"
    assert judged_summary_line(rs, judge(rs, ())) == (
        "2 obligations: 1 proved, 1 refuted; 1 failing requirement(s), 0 accepted finding(s), "
        "0 finding(s) of a new class, 0 stale acceptance(s)"
    )


def _accepted_judgement(reason: str) -> Judgement:
    r = Result(
        "SIM-NO-COLLISION", "fuzz", "corrected", "requirement", Verdict.refuted, 1.0, "s", WITNESS["fuzz"], details=fuzz_details()
    )
    sig = signature(r)
    assert sig is not None
    return judge([r], (Acceptance(sig, reason, "accept.toml: accept[0]"),))


def test_closing_accepted_lines_keep_every_word_of_the_reason() -> None:
    """A long reason is wrapped onto indented lines, never cut: its words all appear, in order."""
    reason = " ".join(f"word{i}" for i in range(80))
    lines = closing_lines(_accepted_judgement(reason))
    assert " ".join(" ".join(lines).split()).endswith(reason)


def test_closing_lines_stay_within_the_width() -> None:
    """Every printed line of a wrapped acceptance fits the width (no word is longer)."""
    lines = "\n".join(closing_lines(_accepted_judgement("lorem ipsum " * 40), width=80)).splitlines()
    assert len(lines) > 1 and all(len(line) <= 80 for line in lines)


def test_judgement_round_trips_through_results_json() -> None:
    """The overall verdict, acceptances and findings read back from results.json equal the written ones."""
    j = _accepted_judgement("why")
    run = RunResults((), {}, "0.1.0", judged=j.record)
    assert RunResults.from_json(json.loads(run.dumps())).judged == j.record


def test_judged_run_exit_code_is_the_overall_verdicts() -> None:
    """A judged run's exit code is its overall verdict's, not a recount of failing results."""
    j = judge([_r(Verdict.refuted, "audit", variant="printed")], ())
    assert RunResults((), {}, "x", judged=j.record).exit_code == j.overall.exit_code == 1
