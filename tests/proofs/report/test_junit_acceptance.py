"""JUnit with acceptances: accepted findings are skipped, stale acceptances are failures, and the
overall verdict is a suite of its own that fails exactly when the exit code is 1."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import replace

from proofs.records import Signature
from proofs.render.junit import junit_xml
from proofs.results import Verdict
from proofs.run.acceptance import Acceptance, judge
from tests.proofs.report.conftest import WITNESS, fuzz_details, result

SIG = Signature("SIM-NO-COLLISION", "corrected", "ray", "collision", state="Forward", obstacle="circle", sector="gap 3-4")


def _finding(**witness: str) -> object:
    return result(
        "SIM-NO-COLLISION", Verdict.refuted, kind="fuzz", witness=replace(WITNESS["fuzz"], **witness), details=fuzz_details()
    )


def _suite(root: ET.Element, name: str) -> ET.Element:
    return next(s for s in root.iter("testsuite") if s.get("name") == name)


def test_accepted_finding_is_skipped_not_failed() -> None:
    """The accepted case carries <skipped> with the reason and its suite counts no failure."""
    rs = (_finding(),)
    root = ET.fromstring(junit_xml(rs, judge(rs, (Acceptance(SIG, "by design"),))))  # type: ignore[arg-type]
    suite = _suite(root, "navproof.fuzz")
    assert suite.get("failures") == "0" and suite.get("skipped") == "1"
    assert "by design" in suite.find("testcase/skipped").get("message")  # type: ignore[union-attr]


def test_stale_acceptance_is_a_failure() -> None:
    """A stale acceptance appears as a failing case in a navproof.acceptance suite."""
    rs = (result("SIM-NO-COLLISION", Verdict.not_refuted, kind="sim"),)
    stale = _suite(ET.fromstring(junit_xml(rs, judge(rs, (Acceptance(SIG, "why"),)))), "navproof.acceptance")
    assert stale.get("failures") == "1" and stale.find("testcase/failure") is not None


def test_overall_verdict_is_a_property() -> None:
    """The verdict suite names PASS WITH ACCEPTED RISKS when every refuted requirement is accepted."""
    rs = (_finding(),)
    suite = _suite(ET.fromstring(junit_xml(rs, judge(rs, (Acceptance(SIG, "why"),)))), "navproof.verdict")  # type: ignore[arg-type]
    props = {p.get("name"): p.get("value") for p in suite.iter("property")}
    assert props["verdict"] == "PASS WITH ACCEPTED RISKS" and props["exit_code"] == "0"


def test_strict_verdict_case_fails() -> None:
    """Under strict, the verdict case of an accepted risk is a failure."""
    rs = (_finding(),)
    suite = _suite(ET.fromstring(junit_xml(rs, judge(rs, (Acceptance(SIG, "why"),), strict=True))), "navproof.verdict")  # type: ignore[arg-type]
    assert suite.get("failures") == "1" and suite.find("testcase/failure") is not None


def test_no_requirement_verdict_case_fails() -> None:
    """A run without requirements has a failing verdict case (it is not a PASS)."""
    rs = (result("EQ-3", Verdict.proved, kind="symbolic", role="audit", variant=None),)
    suite = _suite(ET.fromstring(junit_xml(rs)), "navproof.verdict")
    assert suite.find("testcase/failure").get("type") == "NO REQUIREMENTS"  # type: ignore[union-attr]
