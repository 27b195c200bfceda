"""EQ-3 to EQ-8: proved from rigid-body geometry, and wrong variants refuted by the same checks."""

from __future__ import annotations

from collections.abc import Callable

import pytest
import sympy as sp

from proofs.obligation import Outcome
from proofs.results import Verdict
from proofs.symbolic import sensing


@pytest.mark.parametrize("id_", ["EQ-3", "EQ-4", "EQ-5", "EQ-6", "EQ-7", "EQ-8"])
def test_section_2_equations_are_proved(outcome: Callable[..., Outcome], id_: str) -> None:
    """Each of Eq. 3-8 is proved for all symbols."""
    assert outcome(id_).verdict is Verdict.proved


WRONG: dict[str, tuple[Callable[..., Outcome], dict]] = {
    "Eq. 3 with sin and cos swapped": (sensing.check_eq3, {"printed": lambda d, x, y, a: (x + d * sp.sin(a), y + d * sp.cos(a))}),
    "Eq. 4 missing the y term": (sensing.check_eq4, {"printed": lambda xp, yp: xp**2}),
    "Eq. 5 with a minus sign": (
        sensing.check_eq5,
        {"printed": lambda d, x, y, a: sp.sqrt(d**2 + x**2 + y**2 - 2 * d * (x * sp.cos(a) + y * sp.sin(a)))},
    ),
    "Eq. 6 with the rotation transposed": (
        sensing.check_eq6,
        {
            "printed": lambda X, Y, t, x, y, a: sp.Matrix(
                [X + x * sp.cos(t) + y * sp.sin(t), Y - x * sp.sin(t) + y * sp.cos(t), t + a]
            )
        },
    ),
    "Eq. 7 with the rotation transposed": (
        sensing.check_eq7,
        {"printed": lambda X, Y, t, xp, yp: (X + xp * sp.cos(t) + yp * sp.sin(t), Y - xp * sp.sin(t) + yp * sp.cos(t))},
    ),
    "Eq. 8 with atan2's arguments swapped": (
        sensing.check_eq8,
        {"printed": lambda X, Y, XF, YF: (sp.sqrt((XF - X) ** 2 + (YF - Y) ** 2), sp.atan2(XF - X, YF - Y))},
    ),
    "xi = gamma + theta": (sensing.check_eq8, {"printed_xi": lambda g, t: g + t}),
}


@pytest.mark.parametrize("name", list(WRONG))
def test_wrong_variants_are_refuted(name: str) -> None:
    """A deliberately wrong formula is refuted, with a witness, by the check that proves the printed one."""
    check, kwargs = WRONG[name]
    out = check(60.0, **kwargs)
    assert out.verdict is Verdict.refuted and out.witness


def test_eq4_records_the_centre_reading(outcome: Callable[..., Outcome]) -> None:
    """EQ-4 holds only with the body origin read as the robot's centre, and says so in an erratum."""
    e = outcome("EQ-4").details.erratum
    assert e.witness["D_eq4_m"] != e.witness["D_from_centre_m"]


def test_eq8_records_that_xi_needs_wrapping(outcome: Callable[..., Outcome]) -> None:
    """EQ-8's erratum shows gamma - theta leaving (-pi, pi] (gamma = 3, theta = -3 gives 6)."""
    w = outcome("EQ-8").details.erratum.witness
    assert w["xi_printed_rad"] == 6.0 and -3.15 < w["xi_wrapped_rad"] < 3.15
