"""The rectangular footprint's clearance to the world, and a swept check that cannot tunnel.

Clearance is the Euclidean distance between the solid 0.44 x 0.38 m rectangle (placed as the
``Params`` docstring says) and the nearest obstacle, 0 when they overlap. Along an arc every body
point moves at most ``point_speed_bound`` metres per second, so clearance is Lipschitz in time
with that constant. The swept check uses that bound to certify a whole control period free, or
to bisect the period until it finds the first instant the footprint comes within
``contact_tol_m`` of an obstacle: a thin wall crossed within one tick cannot be missed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from nav_impl.sim.kinematics import Pose, arc_pose, point_speed_bound
from nav_impl.sim.world import Array, World
from spec.errors import NavproofError
from spec.params import Params


@dataclass(frozen=True)
class Footprint:
    """The robot rectangle in the body frame: centre (offset_x, 0), half extents."""

    offset_x_m: float
    half_length_m: float
    half_width_m: float

    @staticmethod
    def of(params: Params) -> Footprint:
        """The footprint the parameters describe."""
        return Footprint(params.footprint_x_offset_m, params.length_m / 2, params.width_m / 2)

    @property
    def reach_m(self) -> float:
        """Distance from the body origin to the farthest corner."""
        return math.hypot(abs(self.offset_x_m) + self.half_length_m, self.half_width_m)

    def corners_world(self, pose: Pose) -> Array:
        """The four corners in the world frame, counter-clockwise from rear right."""
        x, y, th = pose
        c, s = math.cos(th), math.sin(th)
        hx, hy, ox = self.half_length_m, self.half_width_m, self.offset_x_m
        pts = [(ox - hx, -hy), (ox + hx, -hy), (ox + hx, hy), (ox - hx, hy)]
        return np.array([(x + c * bx - s * by, y + s * bx + c * by) for bx, by in pts])


@dataclass(frozen=True)
class Contact:
    """The first touch of a swept motion: when (seconds into the motion), where, and what."""

    time_s: float
    pose: Pose
    obstacle: int


def _to_box(pose: Pose, fp: Footprint, X: Array, Y: Array) -> tuple[Array, Array]:
    """World points in the footprint's own frame (box centred at the origin, axis-aligned)."""
    x, y, th = pose
    c, s = math.cos(th), math.sin(th)
    dx, dy = X - x, Y - y
    return c * dx + s * dy - fp.offset_x_m, c * dy - s * dx


def _box_distance(fp: Footprint, bx: Array, by: Array) -> Array:
    """Distance from box-frame points to the solid box."""
    return np.hypot(np.maximum(np.abs(bx) - fp.half_length_m, 0.0), np.maximum(np.abs(by) - fp.half_width_m, 0.0))


def _segments_cross_box(fp: Footprint, ax: Array, ay: Array, ex: Array, ey: Array) -> np.ndarray:
    """Slab test: does segment a + t e, t in [0, 1] (box frame) meet the solid box?"""
    # A zero direction component gives +-inf slab bounds (or NaN on a slab face, which fails the
    # test; the end point then lies on the box and its distance, 0, catches the contact).
    with np.errstate(divide="ignore", invalid="ignore"):
        ix, iy = 1.0 / ex, 1.0 / ey
        tx1, tx2 = (-fp.half_length_m - ax) * ix, (fp.half_length_m - ax) * ix
        ty1, ty2 = (-fp.half_width_m - ay) * iy, (fp.half_width_m - ay) * iy
        enter = np.maximum(np.maximum(np.minimum(tx1, tx2), np.minimum(ty1, ty2)), 0.0)
        leave = np.minimum(np.minimum(np.maximum(tx1, tx2), np.maximum(ty1, ty2)), 1.0)
        return enter <= leave


_CORNER_SIGNS = np.array([[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]])


def clearance(world: World, fp: Footprint, pose: Pose, solid: bool = True) -> tuple[float, int]:
    """(distance from the footprint at ``pose`` to the nearest obstacle, that obstacle's index);
    (inf, -1) in an empty world, (0, i) when the footprint overlaps obstacle i.

    ``solid=False`` skips the test for a footprint wholly inside a polygon: a footprint that moves
    continuously from a clear pose must touch an edge before it can be inside, so the closed
    loop, whose start pose was checked with ``solid=True``, never needs it.
    """
    best, owner = math.inf, -1
    if world.segments.shape[0]:
        wax, way, wex, wey, _ = world.segment_columns
        x, y, th = pose
        c, s = math.cos(th), math.sin(th)
        ax, ay = _to_box(pose, fp, wax, way)
        ex, ey = c * wex + s * wey, c * wey - s * wex  # the direction rotates, it does not shift
        hx, hy = fp.half_length_m, fp.half_width_m
        cx, cy = _CORNER_SIGNS[:, 0:1] * hx, _CORNER_SIGNS[:, 1:2] * hy
        sp = np.clip(((cx - ax) * ex + (cy - ay) * ey) / (ex * ex + ey * ey), 0.0, 1.0)
        corner = np.min(np.hypot(cx - ax - sp * ex, cy - ay - sp * ey), axis=0)
        d = np.minimum(np.minimum(_box_distance(fp, ax, ay), _box_distance(fp, ax + ex, ay + ey)), corner)
        d[_segments_cross_box(fp, ax, ay, ex, ey)] = 0.0
        j = int(np.argmin(d))
        best, owner = float(d[j]), int(world.segment_owner[j])
    cir = world.circles
    if cir.shape[0]:
        qx, qy = _to_box(pose, fp, cir[:, 0], cir[:, 1])
        d = np.maximum(_box_distance(fp, qx, qy) - cir[:, 2], 0.0)
        j = int(np.argmin(d))
        if d[j] < best:
            best, owner = float(d[j]), int(world.circle_owner[j])
    if solid and best > 0.0 and world.polygon_edges.any():
        # A footprint wholly inside a polygon touches no edge; its centre gives it away.
        x, y, th = pose
        inside = world.polygon_at(x + fp.offset_x_m * math.cos(th), y + fp.offset_x_m * math.sin(th))
        if inside >= 0:
            return 0.0, inside
    return best, owner


def first_contact(
    world: World,
    fp: Footprint,
    pose: Pose,
    v_mps: float,
    omega_radps: float,
    period_s: float,
    c_start: float,
    c_end: float,
    contact_tol_m: float,
) -> Contact | None:
    """The earliest instant in [0, period] at which the footprint's clearance is within
    ``contact_tol_m``, or None when the whole swept motion keeps clear.

    ``c_start`` and ``c_end`` are the clearances at both ends (already computed by the caller).
    An interval [a, b] is certified free when (c_a + c_b - L (b - a)) / 2 > tol, the least a
    clearance with Lipschitz constant L can dip to between the ends; otherwise it is halved and
    the earlier half searched first, so every interval before the one being searched is already
    certified and the first contact found, narrowed down to its left, is the earliest. Intervals
    shorter than ``_MIN_DT_S`` are judged by their ends: within one the footprint moves less than
    L * 1e-9 m, far below any sensible tolerance.
    """

    def contact(t: float) -> Contact:
        p = arc_pose(pose, v_mps, omega_radps, t)
        return Contact(t, p, clearance(world, fp, p, solid=False)[1])

    if math.isnan(c_start) or math.isnan(c_end):
        raise ContactSearchError(f"pose={list(pose)!r}: clearance is NaN (a degenerate obstacle reached the simulator)")
    if c_start <= contact_tol_m:
        return contact(0.0)
    lip = point_speed_bound(v_mps, omega_radps, fp.reach_m)
    if (c_start + c_end - lip * period_s) / 2.0 > contact_tol_m:
        return None
    best = contact(period_s) if c_end <= contact_tol_m else None
    stack = [(0.0, c_start, period_s, c_end)]
    evaluations = 0
    while stack:
        ta, ca, tb, cb = stack.pop()
        if (ca + cb - lip * (tb - ta)) / 2.0 > contact_tol_m or tb - ta < _MIN_DT_S:
            continue
        tm = 0.5 * (ta + tb)
        pm = arc_pose(pose, v_mps, omega_radps, tm)
        cm, om = clearance(world, fp, pm, solid=False)
        evaluations += 1
        if evaluations > MAX_EVALUATIONS or math.isnan(cm):
            raise ContactSearchError(
                f"pose={list(pose)!r}: the contact search over one period (v={v_mps!r}, omega={omega_radps!r})"
                f" did not settle within {MAX_EVALUATIONS} clearance evaluations (clearance {cm!r} at t={tm!r})"
            )
        if cm <= contact_tol_m:
            # A contact at tm: anything later is irrelevant, anything earlier hides in [ta, tm].
            best = Contact(tm, pm, om)
            stack = [(ta, ca, tm, cm)]
            continue
        stack.append((tm, cm, tb, cb))
        stack.append((ta, ca, tm, cm))
    return best


_MIN_DT_S = 1e-9

#: The contact search's evaluation budget. Every interval it halves is at least ``_MIN_DT_S``
#: long, so the search ends in principle, but only after up to 2 * period / _MIN_DT_S
#: evaluations (a NaN clearance certifies nothing); this bound makes it end in seconds. A
#: finite clearance needs evaluations only where it comes within L * dt of the tolerance.
MAX_EVALUATIONS = 1 << 16


class ContactSearchError(NavproofError, RuntimeError):
    """The swept contact search could not settle (NaN clearance or its evaluation budget spent)."""
