"""Pipeline substitution: run every consumer of a variant on another pipeline, for a while.

Mutation analysis (and any test that asks "would the evidence catch this bug?") needs every
consumer that builds a configuration's tree or pipeline (``spec.supervisor.supervisor_tree``,
``spec.pipeline.pipeline``, the compiled caches of ``nav_impl.controller`` and so the simulator's
Controller) to see a changed controller, without a second code path. Inside
``substituted(variant, replacement)`` they do. The state is per process: a worker (a forked lane,
a pool process) installs the substitution it runs under; a fork inherits the one in force.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import TYPE_CHECKING, Protocol

from spec.errors import InputError

if TYPE_CHECKING:
    from spec.params import Params
    from spec.pipeline import Pipeline


class Replacement(Protocol):
    """A substitute pipeline, built from the original one at the parameters, law and policy asked for."""

    def __call__(self, original: Pipeline, params: Params, law: str, policy: str) -> Pipeline: ...


#: variant -> its replacement while a substitution is in force (this process only).
_active: dict[str, Replacement] = {}
#: Called on entry and exit: caches of compiled forms register their clearing here.
_on_change: list[Callable[[], None]] = []


def replacement(variant: str) -> Replacement | None:
    """The replacement in force for ``variant``, or None when it runs as written."""
    return _active.get(variant)


def on_change(clear: Callable[[], None]) -> None:
    """Register ``clear`` (a cache's clearing) to run whenever a substitution starts or ends."""
    _on_change.append(clear)


def _changed() -> None:
    for clear in _on_change:
        clear()


def fixed(pipeline: Pipeline) -> Replacement:
    """The replacement that answers ``pipeline`` whatever the original (built at one parameter set)."""

    def build(original: Pipeline, params: Params, law: str, policy: str) -> Pipeline:
        return pipeline

    return build


@contextmanager
def substituted(variant: str, pipeline: Pipeline | Replacement) -> Iterator[None]:
    """Within the block, ``variant``'s tree and pipeline are ``pipeline`` (a Pipeline, or a
    Replacement that derives one from the original); compiled caches are cleared on entry and exit."""
    from spec.pipeline import Pipeline

    if variant in _active:
        raise InputError(f"variant={variant!r}: a substitution is already in force")
    _active[variant] = fixed(pipeline) if isinstance(pipeline, Pipeline) else pipeline
    _changed()
    try:
        yield
    finally:
        del _active[variant]
        _changed()
