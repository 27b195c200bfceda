"""Erratum records: what the paper prints, what is wrong with it, the numbers, the correction.

An obligation that is refuted, or that holds only under a reading the paper does not state,
carries one of these in ``Outcome.details["erratum"]``; the report renders them from results.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import sympy as sp


@dataclass(frozen=True)
class Erratum:
    """One finding about the paper, with a numeric witness."""

    equation: str
    printed: str
    finding: str
    witness: Mapping[str, Any]
    corrected: str

    def __post_init__(self) -> None:
        assert self.witness, "an erratum needs a numeric witness"
        for k, v in self.witness.items():
            assert isinstance(k, str), k
            assert _numeric(v), (k, v)

    def as_dict(self) -> dict[str, Any]:
        """The record as plain data, for ``Outcome.details["erratum"]``."""
        return {
            "equation": self.equation,
            "printed": self.printed,
            "finding": self.finding,
            "witness": dict(self.witness),
            "corrected": self.corrected,
        }


def _numeric(v: Any) -> bool:
    if isinstance(v, (list, tuple)):
        return all(_numeric(x) for x in v)
    if isinstance(v, str):  # non-finite floats travel as "inf"/"nan", as in the results schema
        return v in ("inf", "-inf", "nan")
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def form(expr: Any) -> str:
    """A printed or corrected form as text (sympy's str for expressions)."""
    return expr if isinstance(expr, str) else sp.sstr(expr)
