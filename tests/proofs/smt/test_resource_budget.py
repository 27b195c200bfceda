"""z3 budgets in resource units: verdicts that do not depend on the wall clock."""

from __future__ import annotations

import time

import pytest
import z3

from proofs.smt import budget as budget_mod
from proofs.smt.budget import Budget, units
from proofs.symbolic.decide import Deadline


def _pigeons(n: int) -> z3.Solver:
    """n + 1 pigeons in n holes: unsat, and hard enough to need many resource units."""
    s = z3.Solver()
    x = [[z3.Bool(f"p{i}_{j}") for j in range(n)] for i in range(n + 1)]
    for row in x:
        s.add(z3.Or(row))
    for j in range(n):
        for i in range(n + 1):
            for k in range(i + 1, n + 1):
                s.add(z3.Or(z3.Not(x[i][j]), z3.Not(x[k][j])))
    return s


@pytest.fixture
def no_backstop(monkeypatch: pytest.MonkeyPatch) -> None:
    """Only the resource units stop a check (a loaded machine cannot reach the wall backstop)."""
    monkeypatch.setattr(budget_mod, "WALL_FACTOR", 1e4)


def test_a_budget_too_small_for_the_query_is_unknown_and_says_so(no_backstop: None) -> None:
    """A query that needs more units than its budget is unknown, named as the z3 budget spent."""
    s = _pigeons(8)
    b = Budget(0.001)
    assert b.check(s) == z3.unknown and "z3 budget spent" in b.why(s)


def test_the_same_query_and_budget_stop_after_the_same_work(no_backstop: None) -> None:
    """Two runs of one query under one budget in units use the same units, whatever their wall time."""
    used = []
    for _ in range(2):
        s = _pigeons(8)
        b = Budget(0.01)
        b.check(s)
        used.append(units(0.01) - b.left)
    assert used[0] == used[1]


def test_a_part_draws_on_its_parent(no_backstop: None) -> None:
    """The units a part of a budget uses are drawn from the budget it is part of."""
    s = _pigeons(8)
    whole = Budget(10.0)
    part = whole.part(0.01)
    part.check(s)
    assert 0 < units(10.0) - whole.left == units(0.01) - part.left


def test_a_part_is_no_larger_than_what_is_left(no_backstop: None) -> None:
    """A part of a spent budget is spent too, and a check on it is not run."""
    s, t = _pigeons(8), _pigeons(3)
    whole = Budget(0.001)
    whole.check(s)
    assert whole.part(5.0).check(t) is None


def test_the_wall_backstop_is_named_when_it_stops_a_check(monkeypatch: pytest.MonkeyPatch) -> None:
    """A check stopped by the wall backstop, not by its units, says so."""
    monkeypatch.setattr(budget_mod, "WALL_FACTOR", 1e-3)
    s = _pigeons(10)
    b = Budget(50.0)  # 100 million units: only the 50 ms backstop can stop the query
    assert b.check(s) == z3.unknown and "wall backstop" in b.why(s)


def test_waiting_for_the_cpu_does_not_spend_a_sympy_budget() -> None:
    """A sympy deadline counts the process's CPU time, so time spent waiting (a loaded machine) is free."""
    d = Deadline(0.05)
    time.sleep(0.2)
    d.check()  # raises BudgetExceeded if the wait counted
    assert d.elapsed_s < 0.05


def test_a_part_keeps_its_parents_wall_backstop() -> None:
    """A short part of a budget is stopped by its units, not by a wall backstop of its own."""
    whole = Budget(100.0)
    assert whole.part(0.001).wall_deadline == whole.wall_deadline
