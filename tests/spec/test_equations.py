"""spec.equations holds the printed forms and navproof's readings, and imports only sympy."""

from __future__ import annotations

import ast
import math
import sys
from pathlib import Path

import sympy as sp
from hypothesis import given
from hypothesis import strategies as st

from spec import equations as E

coord = st.floats(-5, 5, allow_nan=False).filter(lambda v: abs(v) > 1e-3)


def test_spec_equations_imports_only_sympy_and_stdlib() -> None:
    """The module imports sympy, the standard library and nothing else."""
    tree = ast.parse(Path(E.__file__).read_text(encoding="utf-8"))
    names = {a.name.split(".")[0] for n in ast.walk(tree) if isinstance(n, ast.Import) for a in n.names}
    names |= {n.module.split(".")[0] for n in ast.walk(tree) if isinstance(n, ast.ImportFrom) and n.module}
    assert names - {"sympy", "spec"} <= set(sys.stdlib_module_names)


def test_eq5_is_the_printed_square_root() -> None:
    """Eq. 5 evaluates to the printed root at a Table 1 sensor (0.5 m reading on sensor 3)."""
    got = float(E.eq5(0.5, 0.166, 0.027, 0.175))
    want = math.sqrt(0.25 + 0.166**2 + 0.027**2 + 2 * 0.5 * (0.166 * math.cos(0.175) + 0.027 * math.sin(0.175)))
    assert math.isclose(got, want, rel_tol=1e-12)


def test_eq9_prints_the_centre_label_twice() -> None:
    """The transcription keeps the paper's misprint: the first two lines are both labelled C."""
    assert [label for label, _ in E.EQ9_PRINTED] == ["C", "C", "R", "min"]


def test_printed_eq16_intersections_are_empty() -> None:
    """Evaluated, the printed second and third branch sets of Eq. 16 are empty (phi_0 = 1)."""
    sets = E.eq16_sets(sp.Integer(1))
    assert all(sp.Intersection(*s.args) is sp.S.EmptySet for s in sets[1:])


def test_union_reading_covers_the_headings() -> None:
    """Read as unions, Eq. 16's three explicit sets and 'otherwise' cover [-pi, pi] (phi_0 = 1)."""
    explicit = sp.Union(*E.eq16_sets_union(sp.Integer(1)))
    rest = sp.Complement(sp.Interval(-sp.pi, sp.pi), explicit)
    assert sp.Union(explicit, rest) == sp.Interval(-sp.pi, sp.pi) and rest is not sp.S.EmptySet


@given(x=coord, y=coord)
def test_corrected_heading_equals_eq14_off_the_axis(x: float, y: float) -> None:
    """atan2(2xy, x^2 - y^2) is Eq. 14's heading (mod 2 pi) wherever y_k != 0."""
    a = float(E.heading_on_arc(sp.Float(x), sp.Float(y)))
    b = float(E.eq14(sp.Float(x), sp.Float(y)))
    assert abs(math.remainder(a - b, 2 * math.pi)) < 1e-9


def test_navproof_reading_of_eq14_on_the_axis() -> None:
    """On the x-axis navproof's Eq. 14 is 0 ahead and at the origin, pi straight behind."""
    f = E.eq14_navproof
    assert (f(sp.Integer(2), sp.Integer(0)), f(sp.Integer(-2), sp.Integer(0)), f(sp.Integer(0), sp.Integer(0))) == (0, sp.pi, 0)


def test_arc_law_stops_at_the_origin() -> None:
    """navproof's arc law commands (0, 0) for the point (0, 0)."""
    assert E.arc_law(sp.Integer(0), sp.Integer(0), 1, E.v_max, E.omega_max) == (0, 0)
