"""The safety report: one document assembled from a check's evidence, written as report.html,
report.md, results.json and junit.xml."""

from __future__ import annotations

from pathlib import Path

from proofs.render.junit import junit_xml
from proofs.report.assemble import build_document
from proofs.report.evidence import Evidence
from proofs.report.html import render_html
from proofs.report.markdown import render_markdown


def write_report(ev: Evidence, folder: str | Path) -> list[Path]:
    """Write the four report files into ``folder`` (a staging folder: publication is the caller's)."""
    folder = Path(folder)
    doc = build_document(ev, folder / ev.scenario_dir)
    files = {
        "results.json": ev.run.dumps(),
        "junit.xml": junit_xml(ev.run.results, ev.judgement),
        "report.md": render_markdown(doc),
        "report.html": render_html(doc),
    }
    out = []
    for name, text in files.items():
        path = folder / name
        path.write_text(text, encoding="utf-8")
        out.append(path)
    return out


__all__ = ["Evidence", "build_document", "write_report"]
