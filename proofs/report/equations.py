"""The equations section: every symbolic obligation, and the errata as equation / printed / finding
/ witness / corrected, with formulas typeset as MathML by sympy's presentation printer."""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET
from collections.abc import Mapping
from typing import Any

from proofs.report.badge import config_name, note, verdict_badge
from proofs.report.document import Block, Code, Inline, Math, Para, Section, Strong, Table, Text
from proofs.report.evidence import Evidence
from proofs.results import Result

# Formulas are parsed only when they look like arithmetic: parse_expr evaluates Python, and
# although every erratum comes from navproof's own obligations, nothing else needs to pass.
_KEEP = {"pi", "True", "False", "oo"}
_PROSE = re.compile(r"[A-Za-z]{3,},? [a-z]{2,} ")
_FORMULA = re.compile(r"^[A-Za-z0-9_ +\-*/().,^<>=!]+$")


def _mathml_expr(text: str) -> str | None:
    if not _FORMULA.match(text) or "__" in text:
        return None
    try:
        import sympy as sp
        from sympy.parsing.sympy_parser import parse_expr
        from sympy.printing.mathml import mathml

        # A bare name is a symbol even where sympy knows a function of that name (gamma, beta).
        names = {n: sp.Symbol(n) for n in re.findall(r"\b([A-Za-z_]\w*)\b(?!\s*[(.])", text) if n not in _KEEP}
        # Piecewise only becomes a case list when evaluated; the text is sympy's own form anyway.
        expr = parse_expr(text, local_dict=names, evaluate="Piecewise(" in text)
        out = _piecewise(expr) if isinstance(expr, sp.Piecewise) else mathml(expr, printer="presentation")
    except Exception:
        return None
    # sympy leaves the relation operators < and > unescaped inside <mo>.
    out = out.replace("<mo><</mo>", "<mo>&lt;</mo>").replace("<mo>></mo>", "<mo>&gt;</mo>")
    try:
        # Well-formedness only: HTML's named entities (&InvisibleTimes;) are unknown to XML.
        ET.fromstring(re.sub(r"&[A-Za-z]+;", "&#8290;", f"<math>{out}</math>"))
    except ET.ParseError:
        return None
    return out


def _piecewise(expr: Any) -> str:
    """A case list with a brace (sympy's presentation printer writes Piecewise as a function call)."""
    from sympy.printing.mathml import mathml

    rows = []
    for value, cond in expr.args:
        when = (
            "<mtext>otherwise</mtext>"
            if cond is True or str(cond) == "True"
            else ("<mtext>if&#160;</mtext>" + mathml(cond, printer="presentation"))
        )
        rows.append(f"<mtr><mtd>{mathml(value, printer='presentation')}</mtd><mtd>{when}</mtd></mtr>")
    return f'<mrow><mo>{{</mo><mtable columnalign="left">{"".join(rows)}</mtable></mrow>'


def formula(text: str) -> Inline:
    """A formula as MathML when sympy can read it (``lhs = rhs`` too), else as code (or text, for prose)."""
    s = text.strip()
    if "; " in s:  # several formulas in one field
        parts = [formula(p) for p in s.split("; ")]
        if all(isinstance(p, Math) for p in parts):
            inner = '<mo>;</mo><mspace width="1em"/>'.join(
                p.mathml[len('<math display="inline">') : -len("</math>")] for p in parts if isinstance(p, Math)
            )
            return Math(f'<math display="inline"><mrow>{inner}</mrow></math>', s)
    whole = _mathml_expr(s)
    if whole:
        return Math(f'<math display="inline">{whole}</math>', s)
    parts = s.split(" = ")
    rendered = [_mathml_expr(p) for p in parts] if len(parts) > 1 else []
    if rendered and all(rendered):
        inner = "<mo>=</mo>".join(f"<mrow>{m}</mrow>" for m in rendered if m)
        return Math(f'<math display="inline"><mrow>{inner}</mrow></math>', s)
    # Prose ("branches 3-4: omega = ...") reads better as text than as code.
    return s if _PROSE.search(s) else Code(s)


def _value(x: Any) -> Text:
    if x is None:
        return ("",)
    if isinstance(x, str):
        return (formula(x),)
    if isinstance(x, Mapping):
        return (Code(" ".join(f"{k}={_short(v)}" for k, v in x.items())),)
    if isinstance(x, (list, tuple)):
        return tuple(p for i, v in enumerate(x) for p in (("; ",) if i else ()) + _value(v))
    return (Code(_short(x)),)


def _short(v: Any) -> str:
    if isinstance(v, float):
        return f"{v:.6g}"
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_short(x) for x in v) + "]"
    return str(v)


def erratum_of(result: Result) -> Mapping[str, Any] | None:
    """The erratum record a symbolic result carries, if any."""
    e = result.details.get("erratum")
    return e if isinstance(e, Mapping) else None


def equations_section(ev: Evidence) -> Section:
    """Every symbolic obligation, then the errata."""
    sym = [r for r in ev.run.results if r.kind == "symbolic"]
    j = ev.judgement
    blocks: list[Block] = [
        Para(
            (
                "Each equation of the paper is derived from the geometry or the kinematics and compared with its printed "
                "form; obligations about the configurations (footprint, security zone, one-step clearance, the velocity "
                "law in use) are checked at each configuration's parameters.",
            )
        )
    ]
    if not sym:
        blocks.append(Para(("No symbolic obligation ran in this run.",)))
        return Section("equations", "Equations and errata", tuple(blocks))
    rows = tuple(
        (
            (Code(r.id),),
            (config_name(r),),
            (r.role,),
            (verdict_badge(r, j),),
            (r.statement,),
            (Code(note(r)[:160]) if note(r) else "",),
        )
        for r in sym
    )
    blocks.append(
        Table(
            ("obligation", "configuration", "role", "verdict", "statement", "witness / message"),
            rows,
            caption="Symbolic obligations",
        )
    )
    errata = [(r, e) for r in sym if (e := erratum_of(r)) is not None]
    cards: list[Block] = [
        Para(
            (
                f"{len(errata)} erratum record(s), each from a refuted obligation or one that holds "
                "only under a reading the paper does not state.",
            )
        )
    ]
    for r, e in errata:
        rows = (
            ((Strong("printed"),), _value(e.get("printed"))),
            ((Strong("finding"),), (str(e.get("finding", "")),)),
            ((Strong("witness"),), _value(e.get("witness"))),
            ((Strong("corrected"),), _value(e.get("corrected"))),
            ((Strong("obligation"),), (Code(r.id), f" ({config_name(r)}) ", verdict_badge(r, j))),
        )
        eq = str(e.get("equation", r.id))
        cards.append(Table(("", ""), rows, caption=f"{'Eq. ' if eq[:1].isdigit() else ''}{eq} ({config_name(r)})"))
    if not errata:
        cards = [Para(("No obligation of this run produced an erratum.",))]
    blocks.append(Section("errata", "Errata", tuple(cards)))
    return Section("equations", "Equations and errata", tuple(blocks))
