"""IMPL-*: the code that runs (nav_impl, the compiled pipeline) is proved equal to the sympy equations
where it is a pipeline stage and agrees with them on 1,000+ points; wrong implementations do not."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pytest

from nav_impl import geometry as G
from proofs.obligation import Outcome
from proofs.records import SymbolicDetails
from proofs.results import Verdict
from proofs.symbolic import agreement, stages
from proofs.symbolic.decide import Deadline
from spec.params import CORRECTED, PAPER
from spec.rules import Atan2, Cmp, Cond, Const, Dist, Expr, Min, Mul, Named, Param, Rebuild, Sqrt
from tests.proofs.symbolic.pipeline_mutants import mutant

CASES = list(agreement.CHECKS)


#: The stages of the compiled pipeline, whose own expressions are proved equal to their equations
#: (the laws' (v, omega), Eq. 16 and the arc law, pass the output limiter, whose cases sympy and z3
#: leave open: those stay samples).
PROVED = ("IMPL-EQ-5", "IMPL-EQ-9", "IMPL-EQ-13", "IMPL-EQ-14", "IMPL-EQ-15")


@pytest.mark.parametrize("params", [PAPER, CORRECTED], ids=["paper", "corrected"])
@pytest.mark.parametrize("id_", CASES)
def test_implementation_agrees_with_the_equation(id_: str, params: object) -> None:
    """A pipeline stage is proved (proof closed, sample agreeing); any other check is a sample, not_refuted."""
    with np.errstate(all="ignore"):
        verdict = agreement.CHECKS[id_][1](60.0, params=params).verdict
    assert verdict is (Verdict.proved if id_ in PROVED else Verdict.not_refuted)


@pytest.mark.parametrize("id_", ["IMPL-EQ-16", "IMPL-ARC"])
def test_a_law_stays_a_sample_naming_its_open_case(id_: str, outcome: Callable[..., Outcome]) -> None:
    """A velocity law whose proof does not close is not_refuted, naming the open case, and says it is a sample."""
    out = outcome(id_)
    assert out.verdict is Verdict.not_refuted and "open case" in out.message and "a sample, not a proof" in out.message


def test_a_closed_proof_with_a_disagreeing_sample_is_refuted() -> None:
    """A proof that closes does not outvote a sample that disagrees: the float lowering is refuted."""
    x = np.arange(float(agreement.MIN_POINTS))
    out = agreement.agree([agreement.compare("wrong", {"x": x}, x, x + 1.0)], [("identity", Verdict.proved, None)])
    assert out.verdict is Verdict.refuted


def test_an_open_proof_leaves_the_sample_not_refuted() -> None:
    """An agreeing sample beside a proof that did not close is not_refuted, naming the open step, never proved."""
    x = np.arange(float(agreement.MIN_POINTS))
    out = agreement.agree([agreement.compare("same", {"x": x}, x, x)], [("identity of x", Verdict.unknown, None)])
    assert out.verdict is Verdict.not_refuted and "identity of x" in out.message


@pytest.mark.parametrize("id_", CASES)
def test_agreement_records_its_sample(id_: str, outcome: Callable[..., Outcome]) -> None:
    """Each IMPL-* outcome records at least 1,000 sampled points and the span of every input it sampled."""
    out = outcome(id_)
    assert isinstance(out.details, SymbolicDetails) and out.details.sampling is not None
    assert out.details.sampling.points >= agreement.MIN_POINTS and out.details.sampling.domain
    assert all(s.low <= s.high for s in out.details.sampling.domain if s.low == s.low)


def test_checks_cover_a_thousand_points(outcome: Callable[..., Outcome]) -> None:
    """Every agreement step compares at least 1,000 points."""
    steps = [s.name for s in outcome("IMPL-EQ-3").details.steps]
    assert all(int(s.split(" on ")[-1].split()[0]) >= agreement.MIN_POINTS for s in steps if " on " in s)


def test_too_few_points_decide_nothing() -> None:
    """A comparison on fewer than 1,000 points is unknown, even when the values agree."""
    x = np.arange(10.0)
    assert agreement.compare("tiny", {"x": x}, x, x).step[1] is Verdict.unknown


class _ScaledSqrt(Rebuild):
    """Eq. 5's root off by one part in a million."""

    def sqrt(self, node: Sqrt, a: Expr) -> Expr:
        return Mul(Const(1 + 1e-6), Sqrt(a))


class _DoubledThreshold(Rebuild):
    """Eq. 15 against 2 d-bar_min."""

    def param(self, node: Param) -> Expr:
        return Mul(Const(2.0), node) if node.name == "dmin_bar_m" else node


class _OpenFirstBranch(Rebuild):
    """Eq. 16's first branch |phi_d| <= phi_0 made open: phi_d = phi_0 falls to the next one."""

    def cmp(self, node: Cmp, a: Expr, b: Expr) -> Cond:
        return Cmp("<" if node.op == "<=" and b == Param("phi0_rad") else node.op, a, b)


class _DroppedSensor(Rebuild):
    """A region minimum that leaves out its first sensor."""

    def minimum(self, node: Min, args: tuple[Expr, ...]) -> Expr:
        return Min(args[1:]) if len(args) > 2 and all(isinstance(x, Dist) for x in args) else Min(args)


class _Straightened(Rebuild):
    """The arc law's curvature halved."""

    def named(self, node: Named, expr: Expr) -> Expr:
        return Named(node.name, Mul(Const(0.5), expr) if node.name.startswith("kappa[") else expr)


def test_scaled_distance_is_refuted() -> None:
    """The pipeline's D_i off by one part in a million is refuted, with the point and both values."""
    out = agreement.check_eq5(60.0, params=PAPER, program=mutant(_ScaledSqrt()))
    assert out.verdict is Verdict.refuted and {"d", "impl_0", "spec_0"} <= set(out.witness.names())


def test_region_minimum_missing_a_sensor_is_refuted() -> None:
    """Region minima that leave out a sensor are refuted."""
    assert agreement.check_eq9(60.0, params=PAPER, program=mutant(_DroppedSensor())).verdict is Verdict.refuted


def test_halved_curvature_is_refuted() -> None:
    """The arc law with half its curvature is refuted by IMPL-EQ-13 and IMPL-ARC."""
    for check in (agreement.check_eq13, agreement.check_arc):
        with np.errstate(all="ignore"):
            assert check(60.0, params=CORRECTED, program=mutant(_Straightened())).verdict is Verdict.refuted


def test_swapped_sonar_axes_are_refuted() -> None:
    """sonar_points_body with cos and sin swapped is refuted."""

    def swapped(d: np.ndarray, p: object) -> tuple[np.ndarray, np.ndarray]:
        x, y = G.sonar_points_body(d, p)
        return y, x

    assert agreement.check_eq3(60.0, params=PAPER, impl=swapped).verdict is Verdict.refuted


def test_open_first_branch_is_refuted() -> None:
    """Eq. 16 with its first branch made open disagrees at phi_d = phi_0."""
    with np.errstate(all="ignore"):
        out = agreement.check_eq16(60.0, params=PAPER, program=mutant(_OpenFirstBranch()))
    assert out.verdict is Verdict.refuted


def test_speed_factor_with_a_doubled_threshold_is_refuted() -> None:
    """mu computed against 2 d-bar_min is refuted."""
    out = agreement.check_eq15(60.0, params=PAPER, program=mutant(_DoubledThreshold()))
    assert out.verdict is Verdict.refuted


class _SwappedAtan2(Rebuild):
    """Eq. 14's atan2 with its arguments swapped."""

    def atan2(self, node: Atan2, y: Expr, x: Expr) -> Expr:
        return Atan2(x, y)


#: One wrong formula per proved identity: (stage proof, law, the mutation).
WRONG = {
    "IMPL-EQ-5": (stages.eq5, "eq16", _ScaledSqrt()),
    "IMPL-EQ-9": (stages.eq9, "eq16", _DroppedSensor()),
    "IMPL-EQ-13": (stages.eq13, "arc", _Straightened()),
    "IMPL-EQ-14": (stages.eq14, "eq16", _SwappedAtan2()),
    "IMPL-EQ-15": (stages.eq15, "eq16", _DoubledThreshold()),
    "IMPL-ARC": (stages.arc, "arc", _Straightened()),
}


@pytest.mark.parametrize("id_", sorted(WRONG))
def test_a_wrong_formula_is_not_proved(id_: str) -> None:
    """The symbolic proof of each proved identity does not close on a pipeline with a wrong formula."""
    prove, law, change = WRONG[id_]
    steps = prove(mutant(change)(PAPER, law).pipeline, PAPER, Deadline(60.0))
    assert any(v is not Verdict.proved for _, v, _ in steps)


def test_swapped_atan2_is_refuted() -> None:
    """The generated phi_d with atan2's arguments swapped is refuted by IMPL-EQ-14."""
    with np.errstate(all="ignore"):
        out = agreement.check_eq14(60.0, params=PAPER, program=mutant(_SwappedAtan2()))
    assert out.verdict is Verdict.refuted
