"""Result objects: JSON round-trips, exit codes follow roles, JUnit marks failing requirements."""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET

import pytest

from proofs.render.junit import junit_xml
from proofs.render.table import results_table, verdict_matrix
from proofs.results import Result, RunResults, Verdict
from spec.errors import InputError


def _r(verdict: Verdict, role: str = "requirement", kind: str = "smt", variant: str = "corrected") -> Result:
    witness = {"ranges": [0.1, float("nan")], "rho": float("inf")} if verdict is Verdict.refuted else None
    return Result("SUP-X", kind, variant, role, verdict, 0.5, "a claim", witness)


def test_json_round_trip_keeps_verdicts() -> None:
    """Writing results to JSON and reading them back gives the same ids, roles and verdicts."""
    run = RunResults((_r(Verdict.proved), _r(Verdict.refuted, "audit", variant="printed")), {"p": 1}, "0.1.0")
    back = RunResults.from_json(json.loads(run.dumps()))
    assert [(r.id, r.role, r.verdict) for r in back.results] == [(r.id, r.role, r.verdict) for r in run.results]


def test_non_finite_witness_values_are_valid_json() -> None:
    """NaN and infinity in a witness are written as strings, so the file is strict JSON."""
    text = RunResults((_r(Verdict.refuted),), {}, "0.1.0").dumps()
    assert json.loads(text)["obligations"][0]["witness"]["ranges"][1] == "nan"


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


def test_missing_field_is_named() -> None:
    """Reading a results file with a missing field names it."""
    with pytest.raises(InputError, match="obligation.kind"):
        Result.from_json({"id": "X"})


def test_junit_marks_failing_requirements_only() -> None:
    """JUnit has one failure for a refuted requirement and none for a refuted audit."""
    root = ET.fromstring(junit_xml([_r(Verdict.refuted), _r(Verdict.refuted, "audit", variant="printed")]))
    assert len(root.findall(".//failure")) == 1 and len(root.findall(".//testcase")) == 2


def test_table_and_matrix_show_every_verdict() -> None:
    """The table lists each result and the matrix has a column per variant."""
    rs = [_r(Verdict.proved), _r(Verdict.refuted, "audit", variant="printed")]
    assert "refuted" in results_table(rs) and verdict_matrix(rs).splitlines()[0].split()[1:] == ["printed", "corrected"]
