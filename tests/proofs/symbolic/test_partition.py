"""EQ-9 to EQ-11: region sets from the sensor angles, the forward rectangle from its geometry."""

from __future__ import annotations

from collections.abc import Callable

import sympy as sp

from proofs.obligation import Outcome
from proofs.results import Verdict
from proofs.symbolic import partition
from spec.params import PAPER
from spec.regions import regions

CORRECTED_EQ9 = (("L", (0, 1, 2)), ("C", (2, 3, 4, 5)), ("R", (5, 6, 7)), ("min", (0, 1, 2, 3, 4, 5, 6, 7)))


def test_eq9_is_refuted_by_two_different_centre_minima(outcome: Callable[..., Outcome]) -> None:
    """As printed, the two lines labelled D^C give different values on one distance vector."""
    out = outcome("EQ-9")
    assert out.verdict is Verdict.refuted and out.witness["line_1_DC"] != out.witness["line_2_DC"]


def test_eq9_with_the_left_label_is_proved() -> None:
    """With its first line labelled D^L, Eq. 9 follows from the angles (closed sectors, 1e-3 rad)."""
    assert partition.check_eq9(60.0, printed=CORRECTED_EQ9).verdict is Verdict.proved


def test_eq9_derivation_matches_spec_regions() -> None:
    """The exact-arithmetic derivation gives spec.regions' sets for Table 1."""
    sets = partition.sector_sets(PAPER, partition.exact(PAPER.sector_tol_rad))
    reg = regions(PAPER)
    assert (sets["L"], sets["C"], sets["R"]) == (reg.left, reg.centre, reg.right)


def test_shared_sensors_sit_just_inside_the_side_sectors(outcome: Callable[..., Outcome]) -> None:
    """Sensors 2 and 5 are 4.0e-4 rad from the +-pi/6 boundary, on the side sectors' side."""
    q = outcome("EQ-9").details.quantities
    assert 3.9e-4 < q["boundary_offsets_rad.sensor_2"] < 4.1e-4 and -4.1e-4 < q["boundary_offsets_rad.sensor_5"] < -3.9e-4


def test_eq10_and_eq11_are_proved(outcome: Callable[..., Outcome]) -> None:
    """Eq. 10 and Eq. 11 follow from the ray / tangent-line intersection."""
    assert outcome("EQ-10").verdict is Verdict.proved and outcome("EQ-11").verdict is Verdict.proved


def test_eq10_with_cosine_is_refuted() -> None:
    """d-bar = (R + D_s - y) / cos(delta) is refuted."""
    assert partition.check_eq10(60.0, printed=lambda R, Ds, y, a: (R + Ds - y) / sp.cos(a)).verdict is Verdict.refuted


def test_eq10_mirror_with_a_sign_error_is_refuted() -> None:
    """The mirror form (R + D_s - y_6) / (-sin delta_6) is refuted."""
    out = partition.check_eq10(60.0, printed_mirror=lambda R, Ds, y, a: (R + Ds - y) / (-sp.sin(a)))
    assert out.verdict is Verdict.refuted


def test_eq11_with_a_minus_sign_is_refuted() -> None:
    """oP-bar with -2 d-bar (...) is refuted."""
    wrong = lambda d, x, y, a: sp.sqrt(d**2 + x**2 + y**2 - 2 * d * (x * sp.cos(a) + y * sp.sin(a)))  # noqa: E731
    assert partition.check_eq11(60.0, printed=wrong).verdict is Verdict.refuted
