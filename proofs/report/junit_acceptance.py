"""JUnit XML for a check: proofs.render.junit's document, with acceptances applied.

An accepted finding becomes a skipped test case (its reason as the message) instead of a failure,
and every stale acceptance a failing case of its own, so a CI dashboard agrees with the exit code.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET

from proofs.render.junit import junit_xml
from proofs.results import Result
from proofs.run.acceptance import Judgement


def check_junit_xml(results: tuple[Result, ...], judgement: Judgement) -> str:
    """The JUnit document of ``results`` as judged."""
    root = ET.fromstring(junit_xml(results))
    for suite in root.iter("testsuite"):
        kind = suite.get("name", "").removeprefix("navproof.")
        # junit_xml writes one case per result, in result order, within its kind's suite.
        skipped = 0
        for case, r in zip(suite.iter("testcase"), [r for r in results if r.kind == kind]):
            a = judgement.acceptance_for(r)
            failure = case.find("failure")
            if a is None or failure is None:
                continue
            case.remove(failure)
            ET.SubElement(case, "skipped", message=f"accepted finding: {a.reason}")
            # Keep the element order JUnit readers expect: outcome before system-out.
            out = case.find("system-out")
            if out is not None:
                case.remove(out)
                case.append(out)
            skipped += 1
        if skipped:
            suite.set("failures", str(int(suite.get("failures", "0")) - skipped))
            suite.set("skipped", str(skipped))
    if judgement.stale:
        suite = ET.SubElement(
            root,
            "testsuite",
            name="navproof.acceptance",
            tests=str(len(judgement.stale)),
            failures=str(len(judgement.stale)),
            errors="0",
            time="0.000",
        )
        for a, outcomes in judgement.stale:
            case = ET.SubElement(suite, "testcase", classname=f"navproof.acceptance.{a.variant}", name=a.key, time="0.000")
            verdicts = ", ".join(r.verdict.value for r in outcomes)
            ET.SubElement(
                case, "failure", message=f"stale acceptance ({a.where})", type="stale"
            ).text = f"the accepted finding is no longer reported (verdicts: {verdicts}); reason was: {a.reason}"
    ET.indent(root)
    return '<?xml version="1.0" encoding="utf-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"
