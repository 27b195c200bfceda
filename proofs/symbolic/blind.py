"""SENSE-BLIND-<MODEL>: what the sonar array cannot see, derived from the sensor table and the beam.

A beam of full aperture a about sensor i's axis covers the wedge between its two edge rays. Between
two neighbouring beams lies a gap bounded by the left beam's right edge and the right beam's left
edge; a circle is missed by both beams exactly when its centre is farther than its radius from both
edge lines, on the gap side (each wedge lies in one closed half-plane of its edge line). Along the
gap's bisector that distance is linear in the range, so sympy derives in closed form, per gap, the
largest hidden circle at each range, the range out to which a circle of a given radius stays hidden,
and where a closing gap closes. Every tabulated point is replayed through the simulator's own
``scan``: a circle just smaller than the bound reads range_max on every sonar, one just larger is read.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import sympy as sp

from nav_impl.geometry import sonar_points_body
from nav_impl.sim.sonar import SonarModel, scan, sonar_model
from nav_impl.sim.world import Array, Circle, World
from proofs.obligation import Obligation, Outcome
from proofs.records import BlindGap, BlindPoint, BlindReach, SymbolicDetails
from proofs.results import Verdict
from proofs.symbolic.decide import Deadline, Step, budgeted, conclude, identity
from spec.configs import Selected
from spec.derived import zone_m
from spec.params import Params

#: The sonar models whose beam geometry the obligation covers (specular reads along the ray model's
#: rays and only loses more echoes, so its blind region contains the ray model's).
MODELS = ("ray", "cone")
#: Ranges along each gap's bisector (m) at which the largest hidden circle is tabulated.
RANGES_M = (0.25, 0.3, 0.4, 0.5, 0.75, 1.0, 1.5, 2.0)
#: Obstacle radii (m) whose hidden range is tabulated (0.016 m: the seed-1 pole).
RADII_M = (0.005, 0.01, 0.016, 0.025, 0.05, 0.1)
#: Relative margin of the replayed circles about the derived bound.
MARGIN = 1e-3

_t = sp.Symbol("t", real=True)
_x1, _y1, _x2, _y2, _a1, _a2 = sp.symbols("x_1 y_1 x_2 y_2 a_1 a_2", real=True)
_ARGS = (_x1, _y1, _a1, _x2, _y2, _a2, _t)


@dataclass(frozen=True)
class Derivation:
    """The gap's geometry for symbolic edges (origins (x_k, y_k), angles a_k), derived once."""

    g1: sp.Expr  # distance of the bisector point at t from edge 1's line, into the gap
    g2: sp.Expr  # the same from edge 2's line
    point: Callable[..., tuple[float, float]]
    distance: Callable[..., float]
    along: Callable[..., float]  # the smaller foot parameter of the point on the two edge rays
    sides: Callable[..., tuple[float, float]]  # n_k . (far edge of beam k): <= 0 when the wedge is on its side


@lru_cache(maxsize=1)
def derivation() -> Derivation:
    """Edge k runs from (x_k, y_k) at angle a_k; its gap-side normal n_k; the bisector is the locus
    n_1 . (c - s_1) = n_2 . (c - s_2), parametrised by arc length t from the body origin's foot."""
    u1, u2 = sp.Matrix([sp.cos(_a1), sp.sin(_a1)]), sp.Matrix([sp.cos(_a2), sp.sin(_a2)])
    n1, n2 = sp.Matrix([u1[1], -u1[0]]), sp.Matrix([-u2[1], u2[0]])
    s1, s2 = sp.Matrix([_x1, _y1]), sp.Matrix([_x2, _y2])
    w = n1 - n2
    ww = (w.T * w)[0]
    foot = w * ((n1.T * s1)[0] - (n2.T * s2)[0]) / ww
    c = foot + _t * sp.Matrix([-w[1], w[0]]) / sp.sqrt(ww)
    g1, g2 = (n1.T * (c - s1))[0], (n2.T * (c - s2))[0]
    tau = sp.Min((u1.T * (c - s1))[0], (u2.T * (c - s2))[0])
    h = sp.Symbol("h", real=True)
    far = (n1.T * sp.Matrix([sp.cos(_a1 + h), sp.sin(_a1 + h)]))[0], (n2.T * sp.Matrix([sp.cos(_a2 - h), sp.sin(_a2 - h)]))[0]
    return Derivation(
        g1,
        g2,
        sp.lambdify(_ARGS, (c[0], c[1]), "math"),
        sp.lambdify(_ARGS, g1, "math"),
        sp.lambdify(_ARGS, tau, "math"),
        sp.lambdify((_a1, _a2, h), far, "math"),
    )


def _readings(params: Params, model: SonarModel, x: float, y: float, r: float) -> Array:
    """What scan reads at the origin pose in a world of one circle."""
    return scan(World((Circle(x, y, r),)), (0.0, 0.0, 0.0), params, model, None)


def _replay(params: Params, model: SonarModel, x: float, y: float, r: float) -> float:
    """The smallest reading scan returns for one circle (range_max: unseen)."""
    return float(np.min(_readings(params, model, x, y, r)))


def _nearest_echo(params: Params, model: SonarModel, x: float, y: float, r: float) -> float:
    """The smallest D_i (echo point's distance from the body origin, Eq. 3-5) among the readings
    below range_max, which is what the controller compares with R + D_s (inf: nothing read)."""
    d = _readings(params, model, x, y, r)
    seen = d < params.range_max_m
    if not seen.any():
        return math.inf
    return float(np.min(np.hypot(*sonar_points_body(d, params))[seen]))


def _inside_body(params: Params, x: float, y: float, r: float) -> bool:
    off, hl, hw = params.footprint_x_offset_m, params.length_m / 2, params.width_m / 2
    return abs(x - off) < hl + r and abs(y) < hw + r


def _gap(params: Params, model: SonarModel, k: int, steps: list[Step]) -> BlindGap:
    """Gap k (right of beam k): its kind, tables and the replay steps that confirm them."""
    d = derivation()
    half = model.aperture_rad / 2
    a, b = params.sensors[k], params.sensors[k + 1]
    edges = (a.x_m, a.y_m, a.delta_rad - half, b.x_m, b.y_m, b.delta_rad + half)
    name = f"gap {k}-{k + 1}"
    side1, side2 = d.sides(edges[2], edges[5], 2 * half)
    ok = side1 <= 1e-12 and side2 <= 1e-12
    verdict = Verdict.proved if ok else Verdict.refuted
    steps.append((f"{name}: each wedge lies in the closed half-plane of its edge", verdict, None))
    g0 = d.distance(*edges, 0.0)
    slope = d.distance(*edges, 1.0) - g0  # g is linear in t (the derivation's g1 is affine in t)
    kind = "closing" if slope < -1e-12 else "opening" if slope > 1e-12 else "parallel"
    closes = -g0 / slope if kind == "closing" else math.inf
    rmax = params.range_max_m
    points: list[BlindPoint] = []
    for t in RANGES_M:
        x, y = d.point(*edges, t)
        rad = d.distance(*edges, t)
        if rad <= 0 or d.along(*edges, t) < 0 or math.hypot(x, y) + rad > rmax or _inside_body(params, x, y, rad):
            continue
        unseen, seen = _replay(params, model, x, y, rad * (1 - MARGIN)), _replay(params, model, x, y, rad * (1 + MARGIN))
        ok = unseen >= rmax and seen < rmax
        steps.append(
            (
                f"{name}: at {t:g} m scan misses a circle of r={rad * (1 - MARGIN):.5g} m and reads one of "
                f"r={rad * (1 + MARGIN):.5g} m",
                Verdict.proved if ok else Verdict.refuted,
                None if ok else {"x_m": x, "y_m": y, "radius_m": rad, "unseen_reading_m": unseen, "seen_reading_m": seen},
            )
        )
        points.append(BlindPoint(t, x, y, rad))
    reaches: list[BlindReach] = []
    for r in RADII_M:
        reaches.append(_reach(params, model, edges, name, kind, g0, slope, r, steps))
    foot = d.point(*edges, 0.0)
    return BlindGap(k, k + 1, kind, edges[2], edges[5], foot, _direction(edges), closes, tuple(points), tuple(reaches))


def _direction(edges: tuple[float, ...]) -> tuple[float, float]:
    d = derivation()
    (x0, y0), (x1, y1) = d.point(*edges, 0.0), d.point(*edges, 1.0)
    return x1 - x0, y1 - y0


def _reach(
    params: Params,
    model: SonarModel,
    edges: tuple[float, ...],
    name: str,
    kind: str,
    g0: float,
    slope: float,
    r: float,
    steps: list[Step],
) -> BlindReach:
    """How far along the bisector a circle of radius r stays unseen, replayed on both sides."""
    if kind != "closing":
        return BlindReach(r, math.inf if g0 + slope > r or kind == "opening" else math.nan, math.nan, False)
    t_r = (r - g0) / slope  # g0 + slope * t_r = r
    d = derivation()
    x, y = d.point(*edges, t_r)
    if t_r <= 0 or _inside_body(params, x, y, r):
        return BlindReach(r, math.nan, math.nan, False)
    # Just beyond the hidden range the circle is read: that first reading decides whether the
    # controller saw it inside its security zone before it vanished.
    hidden = _replay(params, model, *d.point(*edges, t_r - 1e-3), r)
    first = _nearest_echo(params, model, *d.point(*edges, t_r + 1e-3), r)
    ok = hidden >= params.range_max_m and math.isfinite(first)
    steps.append(
        (
            f"{name}: scan misses r={r:g} m inside {t_r:.4g} m and reads it beyond",
            Verdict.proved if ok else Verdict.refuted,
            None if ok else {"x_m": x, "y_m": y, "radius_m": r, "hidden_reading_m": hidden, "first_reading_m": first},
        )
    )
    return BlindReach(r, t_r, first, first >= zone_m(params))


@budgeted
def check_blind(dl: Deadline, params: Params, model: SonarModel) -> Outcome:
    """SENSE-BLIND-<MODEL>: the largest circle every beam misses, per gap and range, and how far out
    a circle of each radius stays hidden, derived and replayed through ``scan``."""
    d = derivation()
    steps: list[Step] = [
        ("the bisector is equidistant from both edge lines, for all edges", *identity(d.g1, d.g2, dl)),
        ("the distance from the edges is affine in the range along the bisector", *identity(sp.diff(d.g1, _t, 2), 0, dl)),
    ]
    gaps = []
    for k in range(len(params.sensors) - 1):
        dl.check()
        gaps.append(_gap(params, model, k, steps))
    out = conclude(steps, details={"aperture_rad": model.aperture_rad, "zone_m": zone_m(params)})
    assert isinstance(out.details, SymbolicDetails)
    details = SymbolicDetails(out.details.steps, None, None, out.details.quantities, tuple(gaps))
    front = next((gp for gp in gaps if gp.kind == "closing" and abs(gp.direction[1]) < 1e-9), None)
    message = out.message
    if out.verdict is Verdict.proved:
        opening = [f"{gp.left}-{gp.right}" for gp in gaps if gp.kind != "closing"]
        message = f"{len(gaps)} gaps derived and replayed; open to range_max: {', '.join(opening) or 'none'}"
        if front is not None:
            message += f"; the dead-ahead gap closes {front.closes_m:.3f} m along its bisector"
    return Outcome(out.verdict, out.witness, message, details)


def requirements(sel: Selected) -> list[Obligation]:
    """One SENSE-BLIND obligation per beam model at the configuration's sensor table."""
    p = sel.config.params

    def ob(name: str) -> Obligation:
        model = sonar_model(name)
        check: Callable[[float], Outcome] = lambda b: check_blind(b, params=p, model=model)  # noqa: E731
        return Obligation(
            f"SENSE-BLIND-{name.upper()}",
            "symbolic",
            f"Between neighbouring {name} beams (aperture {math.degrees(model.aperture_rad):g} deg) at "
            f"{sel.config.name}'s sensor table, a circle centred on the gap's bisector misses both bounding beams "
            "exactly when its radius is below the derived distance to their edges (tabulated per range and per "
            "obstacle radius), and at every tabulated point scan reads range_max on every sonar just inside the bound "
            "and reads the circle just outside it.",
            sel.role,
            sel.config.name,
            check,
            stage="configuration",
        )

    return [ob(name) for name in MODELS]
