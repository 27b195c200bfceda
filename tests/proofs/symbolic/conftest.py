"""Each obligation's check runs at most once per test session: tests share the outcomes."""

from __future__ import annotations

from collections.abc import Callable

import pytest

from proofs.obligation import Obligation, Outcome
from proofs.symbolic import obligations
from spec.configs import select

#: Generous: the runner enforces budgets in production; tests only need a decision.
BUDGET_S = 120.0


@pytest.fixture(scope="session")
def catalogue() -> list[Obligation]:
    """Every symbolic obligation for ``--variant all``."""
    return obligations(select("all"))


@pytest.fixture(scope="session")
def outcome(catalogue: list[Obligation]) -> Callable[[str, str | None], Outcome]:
    """The outcome of obligation (id, variant), computed on first use."""
    cache: dict[tuple[str, str | None], Outcome] = {}
    by_key = {(o.id, o.variant): o for o in catalogue}

    def get(id_: str, variant: str | None = None) -> Outcome:
        if (id_, variant) not in cache:
            cache[(id_, variant)] = by_key[(id_, variant)].check(BUDGET_S)
        return cache[(id_, variant)]

    return get
