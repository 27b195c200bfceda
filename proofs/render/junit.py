"""JUnit XML from results, for CI dashboards: a failing requirement is a <failure>, an error
verdict an <error>; audits pass in JUnit terms and carry their verdict in <system-out>."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Sequence

from proofs.results import Result, Verdict


def junit_xml(results: Sequence[Result]) -> str:
    """A <testsuites> document with one suite per kind."""
    root = ET.Element("testsuites", name="navproof")
    for kind in dict.fromkeys(r.kind for r in results):
        rs = [r for r in results if r.kind == kind]
        suite = ET.SubElement(
            root,
            "testsuite",
            name=f"navproof.{kind}",
            tests=str(len(rs)),
            failures=str(sum(r.fails_run and r.verdict is not Verdict.error for r in rs)),
            errors=str(sum(r.fails_run and r.verdict is Verdict.error for r in rs)),
            time=f"{sum(r.seconds for r in rs):.3f}",
        )
        for r in rs:
            case = ET.SubElement(
                suite, "testcase", classname=f"navproof.{kind}.{r.variant or 'paper'}", name=r.id, time=f"{r.seconds:.3f}"
            )
            text = f"verdict={r.verdict.value} role={r.role}"
            if r.witness:
                text += f" witness: {r.witness_line()}"
            if r.message:
                text += f" ({r.message})"
            if r.fails_run:
                tag = "error" if r.verdict is Verdict.error else "failure"
                ET.SubElement(case, tag, message=f"{r.verdict.value}: {r.statement}", type=r.verdict.value).text = text
            ET.SubElement(case, "system-out").text = text
    ET.indent(root)
    return '<?xml version="1.0" encoding="utf-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"
