"""JUnit XML from results and their judgement, for CI dashboards, rendered once.

A failing requirement is a <failure> and an error verdict an <error>; a finding an acceptance
covers is <skipped> with its reason; every stale acceptance is a failing case of its own (suite
``navproof.acceptance``), and suite ``navproof.verdict`` holds the overall verdict (PASS, PASS WITH
ACCEPTED RISKS, FAIL, NO REQUIREMENTS) as properties and one case that fails exactly when the exit
code is 1, so the dashboard agrees with the exit code. Audits pass in JUnit terms
and carry their verdict in <system-out>.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Sequence

from proofs.records import OverallVerdict, SymbolicDetails
from proofs.results import Result, Verdict
from proofs.run.acceptance import Judgement, judge


def junit_xml(results: Sequence[Result], judgement: Judgement | None = None) -> str:
    """A <testsuites> document: the verdict suite, one suite per kind (and one for stale acceptances)."""
    j = judgement if judgement is not None else judge(results, ())
    failing = {id(r) for r in j.failing}
    root = ET.Element("testsuites", name="navproof")
    _verdict_suite(root, j.overall)
    for kind in dict.fromkeys(r.kind for r in results):
        rs = [r for r in results if r.kind == kind]
        skipped = [r for r in rs if r.fails_run and j.acceptance_for(r) is not None]
        suite = ET.SubElement(
            root,
            "testsuite",
            name=f"navproof.{kind}",
            tests=str(len(rs)),
            failures=str(sum(id(r) in failing and r.verdict is not Verdict.error for r in rs)),
            errors=str(sum(id(r) in failing and r.verdict is Verdict.error for r in rs)),
            time=f"{sum(r.seconds for r in rs):.3f}",
        )
        if skipped:
            suite.set("skipped", str(len(skipped)))
        for r in rs:
            _case(suite, kind, r, j, id(r) in failing)
    if j.stale:
        suite = ET.SubElement(
            root,
            "testsuite",
            name="navproof.acceptance",
            tests=str(len(j.stale)),
            failures=str(len(j.stale)),
            errors="0",
            time="0.000",
        )
        for a, outcomes in j.stale:
            case = ET.SubElement(suite, "testcase", classname=f"navproof.acceptance.{a.variant}", name=a.key, time="0.000")
            verdicts = ", ".join(r.verdict.value for r in outcomes)
            ET.SubElement(
                case, "failure", message=f"stale acceptance ({a.where})", type="stale"
            ).text = f"the accepted finding is no longer reported (verdicts: {verdicts}); reason was: {a.reason}"
    ET.indent(root)
    return '<?xml version="1.0" encoding="utf-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"


def _verdict_suite(root: ET.Element, o: OverallVerdict) -> None:
    # The overall verdict as properties a CI script reads without counting cases, and one case
    # that fails exactly when the run exits 1 (so an accepted risk under --strict shows as failed).
    suite = ET.SubElement(
        root, "testsuite", name="navproof.verdict", tests="1", failures=str(int(o.exit_code != 0)), errors="0", time="0.000"
    )
    props = ET.SubElement(suite, "properties")
    values = (o.verdict.value, str(o.exit_code), o.risk_line() or "none", str(o.strict).lower())
    for name, value in zip(("verdict", "exit_code", "accepted_risks", "strict"), values):
        ET.SubElement(props, "property", name=name, value=value)
    case = ET.SubElement(suite, "testcase", classname="navproof.verdict", name="overall", time="0.000")
    if o.exit_code != 0:
        ET.SubElement(case, "failure", message=o.line(), type=o.verdict.value)
    ET.SubElement(case, "system-out").text = o.line()


def _case(suite: ET.Element, kind: str, r: Result, j: Judgement, fails: bool) -> None:
    case = ET.SubElement(
        suite, "testcase", classname=f"navproof.{kind}.{r.variant or 'paper'}", name=r.id, time=f"{r.seconds:.3f}"
    )
    text = f"verdict={r.verdict.value} role={r.role}"
    if isinstance(r.details, SymbolicDetails) and r.details.sampling is not None:
        text += f" sampled ({r.details.sampling.line()}), not proved"
    if r.witness is not None:
        text += f" witness: {r.witness_line()}"
    if r.message:
        text += f" ({r.message})"
    accepted = j.acceptance_for(r)
    if fails:
        tag = "error" if r.verdict is Verdict.error else "failure"
        ET.SubElement(case, tag, message=f"{r.verdict.value}: {r.statement}", type=r.verdict.value).text = text
    elif accepted is not None and r.fails_run:
        ET.SubElement(case, "skipped", message=f"accepted finding ({accepted.signature.line()}): {accepted.reason}")
    ET.SubElement(case, "system-out").text = text
