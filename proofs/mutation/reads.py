"""What an obligation reads of a configuration's pipeline: the parts (tree, distances, commands, ...)
it consults while it runs on the original, so that a mutant is judged only by the obligations that
can see the part it changes (oracle selection).

The obligation runs under a substitution that answers the original pipeline wrapped in
``_Reading``, a Pipeline whose field reads each leave a mark (a file, so that a forked check's
reads are seen by its parent). The marks over-approximate: a hash, an equality or a copy of the
whole pipeline reads every part, and a read never goes unmarked, so selection is sound (an
obligation that could see a mutant is never skipped) at worst imprecise.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from functools import partial
from pathlib import Path
from typing import Any

from proofs.obligation import Outcome
from spec.params import Params
from spec.pipeline import Pipeline
from spec.substitution import substituted

#: The parts of a pipeline, one per field.
PARTS: tuple[str, ...] = tuple(f.name for f in dataclasses.fields(Pipeline))

#: Where the reads of the check running in this process are marked (empty: not tracking).
_marks: list[Path] = []


class _Reading(Pipeline):
    """The original pipeline, marking each part read (the raw ``__dict__`` counts as every part)."""

    def __getattribute__(self, name: str) -> Any:
        if _marks and (name in PARTS or name == "__dict__"):
            for part in PARTS if name == "__dict__" else (name,):
                (_marks[-1] / part).touch()
        return object.__getattribute__(self, name)


def reading(pipe: Pipeline) -> Pipeline:
    """``pipe`` as a ``_Reading`` (the same value; reads marked while ``tracked`` runs)."""
    return _Reading(**{part: getattr(pipe, part) for part in PARTS})


def _reading(original: Pipeline, params: Params, law: str, policy: str) -> Pipeline:
    return reading(original)


@contextmanager
def _marking(folder: Path) -> Iterator[None]:
    _marks.append(folder)
    try:
        yield
    finally:
        _marks.pop()


def tracked(check: Callable[[float], Outcome], variant: str, folder: str, budget_s: float) -> Outcome:
    """Run ``check`` on the original ``variant``, marking in ``folder`` every part of its pipeline read."""
    Path(folder).mkdir(parents=True, exist_ok=True)
    with substituted(variant, _reading), _marking(Path(folder)):
        return check(budget_s)


def parts_read(folder: str) -> frozenset[str]:
    """The parts a ``tracked`` check marked in ``folder`` (none: it never read the pipeline)."""
    path = Path(folder)
    return frozenset(p.name for p in path.iterdir()) if path.is_dir() else frozenset()


def tracking(check: Callable[[float], Outcome], variant: str, folder: str) -> Callable[[float], Outcome]:
    """``check`` as a tracked check (picklable: a partial of a module function)."""
    return partial(tracked, check, variant, folder)


def changed_parts(original: Pipeline, mutated: Pipeline) -> frozenset[str]:
    """The parts in which ``mutated`` differs from ``original``."""
    return frozenset(part for part in PARTS if getattr(original, part) != getattr(mutated, part))


__all__ = ["PARTS", "changed_parts", "parts_read", "reading", "tracked", "tracking"]
