"""Velocity laws cut into pieces: each branch on a parametrised interval, in normalised units.

A law's command is studied as V = v / (mu v_max) and W = omega / (mu omega_max) on pieces whose
parameter runs over a *numeric* interval, so that sympy's inequality solver decides bounds and
limits for every kappa_0 = omega_max / v_max > 0 at once. A piece that stands for a set of
headings is tied to it by ``covers``: the parametrisation is strictly monotone and its limits
are the set's endpoints.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import sympy as sp
from sympy.calculus.util import continuous_domain

from proofs.results import Verdict
from proofs.symbolic.decide import Deadline, Step, identity, is_zero, limit, never

#: omega_max / v_max, the curvature (1/m) at which both velocity limits bind.
k0 = sp.Symbol("kappa_0", positive=True)


@dataclass(frozen=True)
class Piece:
    """One branch of a law on one parametrised interval (or at one point, when ``var`` is None)."""

    label: str
    branch: int
    var: sp.Symbol | None
    domain: sp.Set
    at: sp.Expr  # the law's input as a function of var (a heading phi_d, or u = kappa / kappa_0)
    V: sp.Expr  # v / (mu v_max)
    W: sp.Expr  # omega / (mu omega_max)
    target: sp.Set | None = None  # the input set the piece stands for (None: not a set of headings)

    def limit(self, end: sp.Expr, side: str) -> tuple[sp.Expr, sp.Expr]:
        """(V, W) as var tends to ``end`` from ``side`` ('+' or '-'); a point piece's own value."""
        if self.var is None:
            return self.V, self.W
        return sp.limit(self.V, self.var, end, side), sp.limit(self.W, self.var, end, side)


def atan_reciprocal_lemma(dl: Deadline) -> Step:
    """atan(z) + atan(1/z) = pi/2 for z > 0: zero derivative on (0, oo) and limit pi/2 at 0+."""
    z = sp.Symbol("z", positive=True)
    e = sp.atan(z) + sp.atan(1 / z)
    dl.check()
    ok = is_zero(sp.diff(e, z), dl) and is_zero(sp.limit(e, z, 0, "+") - sp.pi / 2, dl)
    return ("lemma: atan(z) + atan(1/z) = pi/2 for z > 0", Verdict.proved if ok else Verdict.unknown, None)


def use_lemma(e: sp.Expr, k: sp.Expr) -> sp.Expr:
    """Rewrite atan(1/k) as pi/2 - atan(k) (valid for k > 0 by ``atan_reciprocal_lemma``)."""
    return sp.sympify(e).subs(sp.atan(1 / k), sp.pi / 2 - sp.atan(k))


def covers(piece: Piece, k: sp.Expr, dl: Deadline) -> Step:
    """The piece's parametrisation maps its domain onto its target: strictly monotone, with the
    target's endpoints as limits and the same ends open or closed."""
    name = f"{piece.label}: parametrisation covers the headings"
    if piece.var is None or piece.target is None:
        ok = piece.target is None or bool(piece.target.contains(piece.at))
        return (name, Verdict.proved if ok else Verdict.refuted, None if ok else {"at": piece.at})
    dl.check()
    slope = sp.simplify(sp.diff(piece.at, piece.var))
    rising = slope.is_positive
    if rising is None and slope.is_negative is None:
        return (name, Verdict.unknown, None)
    lo, hi = piece.domain.inf, piece.domain.sup
    ends = [limit(piece.at, piece.var, lo, "+"), limit(piece.at, piece.var, hi, "-")]
    opens = [piece.domain.left_open, piece.domain.right_open]
    if not rising:
        ends, opens = ends[::-1], opens[::-1]
    t = piece.target
    same = (
        is_zero(use_lemma(ends[0] - t.inf, k), dl)
        and is_zero(use_lemma(ends[1] - t.sup, k), dl)
        and bool(opens[0]) == bool(t.left_open)
        and bool(opens[1]) == bool(t.right_open)
    )
    return (name, Verdict.proved if same else Verdict.refuted, None if same else {"lower_end": ends[0], "upper_end": ends[1]})


def within_unit(piece: Piece, dl: Deadline) -> list[Step]:
    """|V| <= 1 and |W| <= 1 on the piece: the violated inequalities have no solution."""
    steps: list[Step] = []
    for name, e in (("|v| <= mu v_max", piece.V), ("|omega| <= mu omega_max", piece.W)):
        if piece.var is None:
            ok = bool(sp.Abs(e) <= 1)
            steps.append((f"{piece.label}: {name}", Verdict.proved if ok else Verdict.refuted, None if ok else {"value": e}))
        else:
            verdict, at = never(sp.Abs(e) > 1, piece.var, piece.domain, dl)
            steps.append((f"{piece.label}: {name}", verdict, None if at is None else {str(piece.var): at}))
    return steps


def continuous_inside(piece: Piece, dl: Deadline) -> Step:
    """V and W have no discontinuity inside the piece's interval."""
    name = f"{piece.label}: continuous inside"
    if piece.var is None:
        return (name, Verdict.proved, None)
    dl.check()
    ok = all(continuous_domain(e, piece.var, piece.domain) == piece.domain for e in (piece.V, piece.W))
    return (name, Verdict.proved if ok else Verdict.unknown, None)


def meet(
    name: str, sides: Sequence[tuple[Piece, sp.Expr, str]], dl: Deadline, witness: Mapping[str, object] | None = None
) -> Step:
    """The pieces meeting at one boundary agree there: all their one-sided limits are equal."""
    values = [p.limit(end, side) for p, end, side in sides]
    first = values[0]
    dl.check()
    ok = all(is_zero(a - b, dl) for other in values[1:] for a, b in zip(first, other))
    if ok:
        return (name, Verdict.proved, None)
    jump = {"V_" + str(i): values[i][0] for i in range(len(values))}
    jump.update({"W_" + str(i): values[i][1] for i in range(len(values))})
    return (name, Verdict.refuted, {**(witness or {}), **jump})


def agree(name: str, a: sp.Expr, b: sp.Expr, dl: Deadline) -> Step:
    """A named identity step (for signs and other closed-form facts)."""
    return (name, *identity(a, b, dl, points=[]))
