"""The report's black-box section: which evidence is proof and which is testing, from the records."""

from __future__ import annotations

from proofs.records import BlackBoxDetails
from proofs.report.assemble import build_document
from proofs.report.blackbox import blackbox_section
from proofs.report.document import Badge, Block, Document, Section, Table
from proofs.report.markdown import render_markdown
from proofs.results import BLACKBOX, Result, Verdict
from proofs.run.acceptance import judge
from tests.proofs.report.conftest import evidence, result

CTL = "ctl.py:decide"


def _box(id_: str, verdict: Verdict, method: str, evidence_: str, examples: int = 0) -> Result:
    return result(id_, verdict, kind=BLACKBOX, variant=CTL, details=BlackBoxDetails(method, evidence_, examples, CTL))


RESULTS = [
    _box("CMD-BOUNDED", Verdict.proved, "z3", "proof"),
    _box("CMD-GOAL-HEADING", Verdict.not_refuted, "hypothesis", "testing", 500),
]


def _markdown(*blocks: Block) -> str:
    return render_markdown(Document("t", "s", (Section("x", "x", blocks),)))


def _section() -> Section:
    got = blackbox_section(RESULTS, judge(tuple(RESULTS), ()), {CTL: {"CMD-PAUSE-STOP": "no state"}})
    assert got is not None
    return got


def test_first_line_names_proof_and_testing() -> None:
    """The section's first paragraph counts the proof and the testing results and names each."""
    first = _markdown(_section().blocks[0])
    assert "1 proof" in first and "(CMD-BOUNDED)" in first and "1 testing" in first and "(CMD-GOAL-HEADING)" in first


def test_a_tested_result_shows_as_testing_not_proved() -> None:
    """A hypothesis result's row shows the evidence badge ``testing`` and the verdict not_refuted, never proved."""
    table = next(b for b in _section().blocks if isinstance(b, Table))
    row = next(r for r in table.rows if any(getattr(c, "text", "") == "CMD-GOAL-HEADING" for c in r[0]))
    badges = [c for cell in row for c in cell if isinstance(c, Badge)]
    assert [b.text for b in badges] == ["testing", "not_refuted"]


def test_not_applicable_properties_are_listed() -> None:
    """A property that does not apply to the black box is named with its reason."""
    md = _markdown(*_section().blocks)
    assert "CMD-PAUSE-STOP" in md and "no state" in md


def test_no_section_without_black_box_results() -> None:
    """A run with no black-box result has no black-box section."""
    plain = [result()]
    assert blackbox_section(plain, judge(tuple(plain), ()), {}) is None


def test_report_holds_the_section() -> None:
    """The assembled report renders the black-box section with its testing row."""
    md = render_markdown(build_document(evidence(list(RESULTS))))
    assert "## Black-box controller" in md and "| `CMD-GOAL-HEADING` |" in md
