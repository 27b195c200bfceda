"""Erratum records built where a symbolic check decides: printed and corrected forms are kept as
data (sympy's text and its presentation MathML, rendered here once), never re-parsed later.

An obligation that is refuted, or that holds only under a reading the paper does not state,
carries one ``proofs.records.Erratum`` in its details; the report renders its fields.
"""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET
from collections.abc import Mapping, Sequence
from typing import Any, TypeAlias

import sympy as sp
from sympy.printing.mathml import mathml

from proofs.records import Erratum, Formula, Point
from proofs.symbolic.decide import floats

#: What a printed or corrected form may be given as: a sympy object (typeset), a Formula, a
#: sentence (text), or several of them.
Forms: TypeAlias = "sp.Basic | Formula | str | Sequence[sp.Basic | Formula | str]"


def typeset(expr: sp.Basic) -> Formula:
    """A sympy expression as a formula: its text and its presentation MathML."""
    expr = sp.sympify(expr)
    out = _piecewise(expr) if isinstance(expr, sp.Piecewise) else mathml(expr, printer="presentation")
    # sympy leaves the relation operators < and > unescaped inside <mo>.
    out = out.replace("<mo><</mo>", "<mo>&lt;</mo>").replace("<mo>></mo>", "<mo>&gt;</mo>")
    # Well-formedness only: HTML's named entities (&InvisibleTimes;) are unknown to XML.
    ET.fromstring(re.sub(r"&[A-Za-z]+;", "&#8290;", f"<math>{out}</math>"))
    return Formula(sp.sstr(expr), out)


def _piecewise(expr: sp.Piecewise) -> str:
    """A case list with a brace (sympy's presentation printer writes Piecewise as a function call)."""
    rows = []
    for value, cond in expr.args:
        when = "<mtext>otherwise</mtext>" if cond is sp.true else "<mtext>if&#160;</mtext>" + mathml(cond, printer="presentation")
        rows.append(f"<mtr><mtd>{mathml(value, printer='presentation')}</mtd><mtd>{when}</mtd></mtr>")
    return f'<mrow><mo>{{</mo><mtable columnalign="left">{"".join(rows)}</mtable></mrow>'


def prose(text: str) -> Formula:
    """A form stated in words (shown as text)."""
    return Formula(text, prose=True)


def code(text: str) -> Formula:
    """A form in ASCII notation that sympy does not hold (shown as code)."""
    return Formula(text)


def _forms(x: Forms) -> tuple[Formula, ...]:
    if isinstance(x, (str, Formula, sp.Basic)):
        return (_form(x),)
    return tuple(_form(f) for f in x)


def _form(x: sp.Basic | Formula | str) -> Formula:
    if isinstance(x, Formula):
        return x
    if isinstance(x, str):
        return prose(x)
    return typeset(x)


def erratum(equation: str, printed: Forms, finding: str, witness: Mapping[Any, Any] | None, corrected: Forms) -> Erratum:
    """One erratum record; ``witness`` holds the numbers that show the finding (an erratum needs them)."""
    return Erratum(equation, _forms(printed), finding, Point.of(floats(witness or {})), _forms(corrected))
