"""The decision machinery: identities, inequalities, budgets, exact numbers, limits."""

from __future__ import annotations

import sympy as sp

from proofs.obligation import Outcome
from proofs.results import Verdict
from proofs.symbolic.decide import Deadline, budgeted, exact, identity, limit, never, settle, value

x = sp.Symbol("x", real=True)


def test_identity_proves_a_true_identity() -> None:
    """sin^2 + cos^2 = 1 is proved."""
    assert identity(sp.sin(x) ** 2 + sp.cos(x) ** 2, 1, Deadline(10))[0] is Verdict.proved


def test_identity_refutes_with_an_exact_witness() -> None:
    """sin^2 - cos^2 = 1 is refuted at a point where the two sides really differ."""
    verdict, point = identity(sp.sin(x) ** 2 - sp.cos(x) ** 2, 1, Deadline(10))
    assert verdict is Verdict.refuted and abs(value(sp.sin(x) ** 2 - sp.cos(x) ** 2 - 1, point)) > 1e-3


def test_never_proves_an_unsatisfiable_violation() -> None:
    """|s| > 1 has no solution on [-1, 1]."""
    assert never(sp.Abs(x) > 1, x, sp.Interval(-1, 1), Deadline(10))[0] is Verdict.proved


def test_never_refutes_with_a_violating_point() -> None:
    """|s| > 1 on [-2, 2] is refuted at a point that violates it."""
    verdict, at = never(sp.Abs(x) > 1, x, sp.Interval(-2, 2), Deadline(10))
    assert verdict is Verdict.refuted and abs(at) > 1


def test_a_spent_budget_gives_unknown() -> None:
    """A budgeted check whose budget is already spent reports unknown, never a pass."""

    @budgeted
    def check(dl: Deadline) -> Outcome:
        dl.check()
        return Outcome(Verdict.proved)

    assert check(-1.0).verdict is Verdict.unknown


def test_exact_keeps_the_decimal_value() -> None:
    """0.22 becomes 11/50, not the binary float's expansion."""
    assert exact(0.22) == sp.Rational(11, 50)


def test_settle_collapses_conditions_the_assumptions_decide() -> None:
    """Piecewise((1, d <= d (1 + u)), (2, True)) is 1 for d > 0, u >= 0."""
    d, u = sp.Symbol("d", positive=True), sp.Symbol("u", nonnegative=True)
    assert settle(sp.Piecewise((1, d <= d * (1 + u)), (2, True))) == 1


def test_fast_limit_agrees_with_sympy() -> None:
    """The substitution limit of pi/2 + atan(1/(k s)) at s -> 0+ is sympy's limit, pi."""
    k, s = sp.Symbol("k", positive=True), sp.Symbol("s", positive=True)
    e = sp.pi / 2 + sp.atan(1 / (k * s))
    assert limit(e, s, 0, "+") == sp.limit(e, s, 0, "+") == sp.pi
