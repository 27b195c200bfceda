"""Seeds that mean something: the same seed draws the same examples in every process.

Two things make a hypothesis search depend on more than its seed. Since 6.131 hypothesis mixes
into its draws literal constants mined from every *local* module loaded (``sys.modules``), so a
campaign draws differently under pytest, in the CLI or after some other import. Hypothesis has no
setting for this (a ``settings.backend`` other than ``"hypothesis"`` turns off the target phase
and the mutator the campaigns rely on), so ``pinned_constants`` replaces the one hook its provider
reads the mined constants through, ``providers._get_local_constants``, with an empty set for the
duration of a campaign, and clears the provider's cache of permitted constants on the way in and
out. ``tests/proofs/fuzz/test_seeding.py`` fails if that hook moves or stops being read.

And a campaign seeded only with ``--seed`` draws the same stream as every other campaign of that
run: ``campaign_seed`` derives a per-campaign seed from the run's seed and the campaign's names.
"""

from __future__ import annotations

import hashlib
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from typing import TypeVar

from hypothesis import HealthCheck, Phase, Verbosity, settings
from hypothesis import seed as hypothesis_seed
from hypothesis.internal.conjecture import providers

_Test = TypeVar("_Test", bound=Callable[..., None])


def campaign_seed(seed: int, *names: str) -> int:
    """A seed for one campaign, from the run's ``seed`` and the campaign's names (obligation id,
    configuration, sonar model): stable across processes and Python versions (no ``hash``)."""
    text = "\x1f".join((str(seed), *names))
    return int.from_bytes(hashlib.sha256(text.encode()).digest()[:8], "big") >> 1


def _no_local_constants() -> providers.Constants:
    # A fresh, empty set per call: the provider unions into nothing it could keep.
    return providers.Constants()


@contextmanager
def pinned_constants() -> Iterator[None]:
    """Within the block, hypothesis draws no constants mined from loaded modules (its built-in
    constants stay), so what a seed draws does not depend on what is imported."""
    previous = providers._get_local_constants
    providers._get_local_constants = _no_local_constants
    providers.CONSTANTS_CACHE.cache.clear()
    try:
        yield
    finally:
        providers._get_local_constants = previous
        providers.CONSTANTS_CACHE.cache.clear()


class Refuted(Exception):
    """Raised inside a campaign's hypothesis test to mark its example a counterexample."""


def run_search(search: Callable[[], None]) -> None:
    """Run one seeded search with pinned constants; a counterexample (``Refuted``) ends it, and the
    search's own record keeps what it found."""
    with pinned_constants():
        try:
            search()
        except Refuted:
            pass


def seeded_search(examples: int, seed: int, phases: Sequence[Phase]) -> Callable[[_Test], _Test]:
    """The settings of every campaign's search (apply over ``@given``): ``examples`` draws from
    ``seed`` alone (no example database), quiet, with no deadline or health check (a slow or much
    filtered world is still a world to try), and one failure reported."""

    def apply(test: _Test) -> _Test:
        pinned = settings(
            max_examples=examples,
            database=None,
            deadline=None,
            derandomize=False,
            print_blob=False,
            report_multiple_bugs=False,
            verbosity=Verbosity.quiet,
            suppress_health_check=list(HealthCheck),
            phases=list(phases),
        )
        return pinned(hypothesis_seed(seed)(test))

    return apply


__all__ = ["Refuted", "campaign_seed", "pinned_constants", "run_search", "seeded_search"]
