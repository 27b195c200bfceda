"""Compiled decisions of a mutated pipeline: wrong implementations of the code that runs, for the
non-vacuity tests of checks that sample or decide it."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace

from nav_impl.compile import CompiledPipeline, compile_pipeline
from spec.params import Params
from spec.pipeline import Command, pipeline
from spec.rules import Cond, Expr, Fold, Rebuild, Tree


def mutant(change: Rebuild) -> Callable[..., CompiledPipeline]:
    """(params, law, policy) -> the compiled pipeline whose every expression (definitions,
    reported quantities, commands) went through ``change``."""
    fold: Fold[Expr, Cond, Tree] = Fold(change)

    def program(params: Params, law: str, policy: str = "sector") -> CompiledPipeline:
        p = pipeline("corrected", params, law, policy)
        mutated = replace(
            p,
            distances=tuple(fold.expr(e) for e in p.distances),
            reported=tuple(fold.expr(e) for e in p.reported),
            commands=tuple(Command(c.state, fold.expr(c.v), fold.expr(c.omega)) for c in p.commands),
        )
        return compile_pipeline(mutated, params)

    return program
