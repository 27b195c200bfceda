"""Rendering: every section from data, text escaped, nothing off the machine, Markdown tables intact."""

from __future__ import annotations

import re
from html.parser import HTMLParser

import sympy as sp

from proofs.records import NodeCoverage, Sampling, SmtDetails, Span, SymbolicDetails
from proofs.report.assemble import build_document
from proofs.report.document import Code, Math
from proofs.report.equations import formulas
from proofs.report.html import render_html
from proofs.report.markdown import render_markdown
from proofs.results import Verdict
from proofs.symbolic.errata import code, erratum, prose, typeset
from tests.proofs.report.conftest import evidence, fuzz_details, result, sim_details

SECTIONS = ("summary", "ledger", "equations", "supervisor", "falsification", "experiment", "run")

R, D_s, y_1, delta_1, d_1 = sp.symbols("R D_s y_1 delta_1 d_1")
ERRATUM = erratum(
    "Eq. 10",
    (R + D_s - y_1) / sp.sin(delta_1),
    "holds only for y_1 < R",
    {"y_1": 0.3},
    sp.Eq(d_1, (R + D_s - y_1) / sp.sin(delta_1)),
)


def _results() -> list:
    return [
        result("EQ-10", Verdict.refuted, kind="symbolic", variant=None, role="audit", details=SymbolicDetails(erratum=ERRATUM)),
        result("SUP-PAUSE-ZONE", Verdict.refuted, variant="printed", role="audit"),
        result("SUP-PAUSE-ZONE", Verdict.proved),
        result("SUP-BRANCH-COVERAGE", details=SmtDetails(coverage=(NodeCoverage("", True), NodeCoverage("ET", False)))),
        result("SIM-NO-COLLISION", Verdict.not_refuted, kind="fuzz", details=fuzz_details(40, "ray")),
    ]


class _Refs(HTMLParser):
    def __init__(self) -> None:
        super().__init__()
        self.refs: list[tuple[str, str, str]] = []

    def handle_starttag(self, tag: str, attrs: list) -> None:
        for k, v in attrs:
            if k in ("src", "href", "xlink:href", "action", "srcset", "poster", "data", "background"):
                self.refs.append((tag, k, v or ""))


def test_every_section_in_html_and_markdown() -> None:
    """Both renderings carry every section anchor."""
    doc = build_document(evidence(_results()))
    html, md = render_html(doc), render_markdown(doc)
    assert all(f'id="{s}"' in html and f'id="{s}"' in md for s in SECTIONS)


def test_text_is_escaped() -> None:
    """A statement containing markup is shown as text, never as markup."""
    html = render_html(build_document(evidence([result(statement="<script>alert(1)</script> & more")])))
    assert "<script>" not in html and "&lt;script&gt;" in html


def test_no_reference_leaves_the_page() -> None:
    """Every src/href is an in-page anchor or a file beside the report; no url() or @import either."""
    html = render_html(build_document(evidence(_results())))
    p = _Refs()
    p.feed(html)
    assert p.refs and all(v.startswith("#") or re.fullmatch(r"[\w./-]+", v) for _, _, v in p.refs)
    assert "url(http" not in html and "@import" not in html and "<script" not in html


def test_markdown_table_cells_escape_pipes() -> None:
    """A '|' inside a statement does not split a Markdown table row."""
    md = render_markdown(build_document(evidence([result(statement="a | b")])))
    assert "a \\| b" in md


def test_matrix_shows_each_variant_verdict() -> None:
    """The verdict matrix row of a property has the verdict of each variant that ran it."""
    doc = build_document(evidence(_results()))
    sup = next(s for s in doc.sections if s.anchor == "supervisor")
    text = render_markdown(type(doc)(doc.title, doc.subtitle, (sup,)))
    row = next(line for line in text.splitlines() if line.startswith("| `SUP-PAUSE-ZONE` |"))
    assert "**refuted**" in row and "**proved**" in row


def test_dead_branch_is_marked() -> None:
    """A path the coverage result lists as unreachable is marked dead in its tree's leaf table."""
    md = render_markdown(build_document(evidence(_results())))
    corrected = md.split('id="tree-corrected"')[1]
    assert "**dead**" in corrected.split("| `ET` |")[1].split("\n")[0]


def test_erratum_formulas_become_mathml() -> None:
    """Printed and corrected forms of an erratum are typeset as MathML."""
    html = render_html(build_document(evidence(_results())))
    errata = html.split('id="errata"')[1].split("</section>")[0]
    assert errata.count("<math") == 2 and "holds only for y_1 &lt; R" in errata


def test_notation_stays_code_and_formulas_become_math() -> None:
    """A form given as ASCII notation is shown as code, a sympy formula as MathML, a sentence as text."""
    x = sp.Symbol("x")
    assert isinstance(formulas((code("__import__('os')"),))[0], Code) and isinstance(formulas((typeset(x**2 + 1),))[0], Math)
    assert formulas((prose("read it as a union"),)) == ("read it as a union",)


def test_replay_that_differs_is_not_plotted() -> None:
    """An experiment whose replay does not match the recorded digest gets a warning, not a plot."""
    from proofs.report.document import Note
    from proofs.report.plots import experiment_figures
    from spec.configs import CONFIGS

    r = result("SIM-PAPER-EXPERIMENT", Verdict.not_refuted, kind="sim", details=sim_details("not-this-run"))
    (out,) = experiment_figures([r], {"corrected": CONFIGS["corrected"]})
    assert isinstance(out, Note) and "digest differs" in out.content[0]


def test_sampled_check_is_shown_as_sampled_never_proved() -> None:
    """An IMPL-* result decided on samples is badged 'not_refuted (sampled)' and listed with its points and spans."""
    sampling = Sampling(1200, (Span("d_m", 0.0, 5.0),))
    r = result("IMPL-EQ-5", Verdict.not_refuted, kind="symbolic", variant=None, details=SymbolicDetails(sampling=sampling))
    md = render_markdown(build_document(evidence([r])))
    rows = [line for line in md.splitlines() if line.startswith("| `IMPL-EQ-5` |")]
    assert rows and all("not\\_refuted (sampled)" in row and "**proved**" not in row for row in rows)
    sampled = md.split('id="sampled"')[1]
    assert "| 1200 |" in sampled and "`d_m in [0, 5]`" in sampled
