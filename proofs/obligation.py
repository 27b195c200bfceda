"""An obligation: a claim with a stable id and a check that a solver or a run decides."""

from __future__ import annotations

import fnmatch
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field

from proofs.records import Details, Witness
from proofs.results import Verdict


@dataclass(frozen=True)
class Outcome:
    """What a check returns; the runner adds id, timing and role to make a Result. ``witness``
    and ``details`` are the typed records of the obligation's kind (``proofs.records``)."""

    verdict: Verdict
    witness: Witness | None = None
    message: str = ""
    details: Details | None = None


@dataclass(frozen=True)
class Obligation:
    """One claim about one configuration (or about the paper, variant None).

    ``check(budget_s)`` must decide the claim within about ``budget_s`` seconds and return an
    Outcome; the runner enforces the budget from outside too, so a check that overruns is
    stopped and reported ``unknown``.
    """

    id: str
    kind: str
    statement: str
    role: str
    variant: str | None
    check: Callable[[float], Outcome] = field(repr=False, compare=False)
    stage: str = ""

    def matches(self, patterns: Sequence[str]) -> bool:
        """Whether the id matches any shell-style pattern (all match when there are none)."""
        return not patterns or any(fnmatch.fnmatchcase(self.id, p) for p in patterns)


def select_obligations(obligations: Iterable[Obligation], patterns: Sequence[str]) -> list[Obligation]:
    """The obligations whose id matches one of ``patterns``."""
    return [o for o in obligations if o.matches(patterns)]
