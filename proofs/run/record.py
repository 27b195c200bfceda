"""The record of a run: its results with the parameters and software versions that produced them."""

from __future__ import annotations

import platform
from collections.abc import Sequence
from typing import TYPE_CHECKING

from proofs import __version__
from proofs.results import BLACKBOX, Result, RunResults
from spec.configs import REQUIREMENT, Selected

if TYPE_CHECKING:
    from proofs.blackbox.function import BlackBox


def params_document(sel: Sequence[Selected]) -> dict[str, object]:
    """The parameters of every selected configuration, for the results file, with the
    command-level properties that do not apply to it and why (``not_applicable``, when any)."""
    from proofs.smt.command import not_applicable

    out: dict[str, object] = {}
    for s in sel:
        skipped = not_applicable(s.config)
        out[s.config.name] = {
            "variant": s.config.variant,
            "law": s.config.law,
            "policy": s.config.policy,
            "role": s.role,
            **({"not_applicable": skipped} if skipped else {}),
            **s.config.params.to_dict(),
        }
    return out


def environment() -> dict[str, str]:
    """Versions of everything that produced the evidence."""
    import hypothesis
    import numpy
    import sympy
    import z3

    return {
        "python": platform.python_version(),
        "numpy": numpy.__version__,
        "sympy": sympy.__version__,
        "hypothesis": hypothesis.__version__,
        "platform": platform.platform(),
        "z3": z3.get_version_string(),
    }


def run_record(results: Sequence[Result], sel: Sequence[Selected], blackbox: BlackBox | None = None) -> RunResults:
    """The results of a run over ``sel`` (or of a black-box controller), with its parameters and this environment."""
    params = params_document(sel)
    if blackbox is not None:
        from proofs.blackbox.judge import not_applicable

        doc = {"variant": BLACKBOX, "role": REQUIREMENT, "not_applicable": dict(not_applicable())}
        params[blackbox.name] = {**doc, **blackbox.params.to_dict()}
    return RunResults(tuple(results), params, __version__, environment())
