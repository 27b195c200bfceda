"""JUnit with acceptances: accepted findings are skipped, stale acceptances are failures."""

from __future__ import annotations

import xml.etree.ElementTree as ET

from proofs.render.junit import junit_xml
from proofs.results import Verdict
from proofs.run.acceptance import Acceptance, judge
from tests.proofs.report.conftest import result


def test_accepted_finding_is_skipped_not_failed() -> None:
    """The accepted case carries <skipped> with the reason and its suite counts no failure."""
    rs = (result("SIM-NO-DEADLOCK", Verdict.refuted, kind="fuzz"),)
    root = ET.fromstring(junit_xml(rs, judge(rs, (Acceptance("SIM-NO-DEADLOCK", "corrected", "by design"),))))
    suite = root.find("testsuite")
    assert suite.get("failures") == "0" and suite.get("skipped") == "1"
    assert "by design" in suite.find("testcase/skipped").get("message")


def test_stale_acceptance_is_a_failure() -> None:
    """A stale acceptance appears as a failing case in a navproof.acceptance suite."""
    rs = (result("SIM-NO-DEADLOCK", Verdict.not_refuted, kind="fuzz"),)
    root = ET.fromstring(junit_xml(rs, judge(rs, (Acceptance("SIM-NO-DEADLOCK", "corrected", "why"),))))
    stale = [s for s in root.iter("testsuite") if s.get("name") == "navproof.acceptance"]
    assert stale and stale[0].get("failures") == "1" and stale[0].find("testcase/failure") is not None
