"""The closed loop of ``nav_impl.sim.episode`` as scalar loops over packed arrays, written for numba.

Each function repeats the reference's IEEE operations in the reference's order (numpy's element
formulas, its argmin that stops at the first NaN, its minimum/maximum that propagate NaN), so that
the compiled loop reproduces the reference bit for bit. ``nav_impl.fast.jit`` writes this module's
text and the pipeline's generated source (``CompiledPipeline.source``, which defines ``run``) into
one file and compiles every function of it with numba; imported as plain Python it is only read.

Packed world: ``segs[M, 7]`` rows (ax, ay, ex, ey, 1/|e|, bx, by), ``seg_own[M]``, ``circ[C, 3]``
rows (x, y, r), ``circ_own[C]``. Sonar ``son[9]``: half aperture (0: one ray), its cos and sin,
cos of the critical angle, min range, noise std, dropout and invalid probabilities, random flag.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

_INF = math.inf
_NAN = math.nan
_MIN_DT_S = 1e-9
_STACK = 128  # the contact search's stack: a depth-first bisection to 1e-9 s holds about 30 intervals

# ---- the pipeline's namespace (nav_impl.compile._NAMESPACE, in numba's scalar terms) ---------------


def _sqrt(x: float) -> float:
    return math.sqrt(x) if x >= 0.0 else math.nan


def _div(a: float, b: float) -> float:
    if b != 0.0:
        return a / b
    if a == 0.0 or a != a:
        return math.nan
    return math.copysign(math.inf, a) * math.copysign(1.0, b)


def _tan(x: float) -> float:
    return math.tan(x) if math.isfinite(x) else math.nan


def _cos(x: float) -> float:
    return math.cos(x) if math.isfinite(x) else math.nan


def _sin(x: float) -> float:
    return math.sin(x) if math.isfinite(x) else math.nan


def _atan2(y: float, x: float) -> float:
    return math.atan2(y, x)


def run(d: Any, rho: float, xi: float) -> Any:
    """Placeholder: the generated module defines the compiled pipeline's ``run`` after this text."""
    raise NotImplementedError


def initial_memory() -> Any:
    """Placeholder: the pipeline's glue (``CompiledPipeline.glue``) defines its initial memory."""
    raise NotImplementedError


def decide(d: Any, rho: float, xi: float, mem: Any) -> Any:
    """Placeholder: the glue's ``run`` from memory ``mem``, writing the next memory into it."""
    raise NotImplementedError


# ---- numpy's element semantics -----------------------------------------------------------------------


def _npmin(a: float, b: float) -> float:
    """np.minimum: NaN if either is NaN, else the smaller (the first on a tie)."""
    if a != a:
        return a
    if b != b:
        return b
    return a if a <= b else b


def _npmax(a: float, b: float) -> float:
    """np.maximum: NaN if either is NaN, else the larger (the first on a tie)."""
    if a != a:
        return a
    if b != b:
        return b
    return a if a >= b else b


def _clip01(x: float) -> float:
    return _npmin(_npmax(x, 0.0), 1.0)


# ---- sonar -------------------------------------------------------------------------------------------


def _seg_t(ox: float, oy: float, ux: float, uy: float, segs: Any, i: int) -> float:
    """World.ray_cast's t for segment row i, or inf where its test fails: the reference's formulas,
    without branches (a parallel wall divides by zero into +-inf or NaN, which the test rejects)."""
    ex, ey = segs[i, 2], segs[i, 3]
    denom = ux * ey - uy * ex
    wx, wy = segs[i, 0] - ox, segs[i, 1] - oy
    t = (wx * ey - wy * ex) / denom
    s = (wx * uy - wy * ux) / denom
    return t if (t >= 0.0) & (s >= 0.0) & (s <= 1.0) else _INF


def _circ_t(ox: float, oy: float, ux: float, uy: float, circ: Any, i: int) -> float:
    """World.ray_cast's t for circle row i, or inf where it is missed: the reference's formulas,
    without branches (the square root of a negative discriminant is never taken)."""
    qx, qy = ox - circ[i, 0], oy - circ[i, 1]
    b = ux * qx + uy * qy
    r = circ[i, 2]
    cc = qx * qx + qy * qy - r * r
    disc = b * b - cc
    t = -b - math.sqrt(disc if disc >= 0.0 else 0.0)
    t = t if (disc >= 0.0) & (t >= 0.0) else _INF
    return 0.0 if cc <= 0.0 else t


def _seg_cos(ux: float, uy: float, segs: Any, j: int) -> float:
    return abs(ux * segs[j, 3] - uy * segs[j, 2]) * segs[j, 4]


def _circ_cos(ox: float, oy: float, ux: float, uy: float, circ: Any, j: int, t: float) -> float:
    nx = ox - circ[j, 0] + t * ux
    ny = oy - circ[j, 1] + t * uy
    return abs(ux * nx + uy * ny) / circ[j, 2] if t > 0.0 else 1.0


def _ray(ox: float, oy: float, ux: float, uy: float, segs: Any, circ: Any) -> tuple[float, float]:
    """World.ray_cast for one ray against every obstacle: (distance or inf, |cos| of the incidence).
    Ties go to the reference's first minimum: the lowest segment row, segments before circles."""
    best, cos_inc, j = _INF, 1.0, -1
    for i in range(segs.shape[0]):
        t = _seg_t(ox, oy, ux, uy, segs, i)
        if t < best:
            best, j = t, i
    if j >= 0:
        cos_inc = _seg_cos(ux, uy, segs, j)
    tb, j = _INF, -1
    for i in range(circ.shape[0]):
        t = _circ_t(ox, oy, ux, uy, circ, i)
        if t < tb:
            tb, j = t, i
    if tb < best:
        cos_inc = _circ_cos(ox, oy, ux, uy, circ, j, tb)
        best = tb
    return best, _npmin(cos_inc, 1.0)


def _ray_in(ox: float, oy: float, ux: float, uy: float, segs: Any, circ: Any, tab: Any, cnt: Any) -> tuple[float, float]:
    """``_ray`` over the obstacles the sector index lists for this ray's direction (``_index``):
    every obstacle it can hit within range is listed, segments before circles, each in row order,
    so a nearest hit within range and its tie-break are ``_ray``'s (a farther one may differ; every
    caller loses an echo beyond range)."""
    s = _sector(ux, uy)
    m = segs.shape[0]
    n = cnt[s]
    best, cos_inc, j = _INF, 1.0, -1
    k = 0
    while k < n and tab[s, k] < m:
        i = tab[s, k]
        t = _seg_t(ox, oy, ux, uy, segs, i)
        if t < best:
            best, j = t, i
        k += 1
    if j >= 0:
        cos_inc = _seg_cos(ux, uy, segs, j)
    tb, j = _INF, -1
    while k < n:
        i = tab[s, k] - m
        t = _circ_t(ox, oy, ux, uy, circ, i)
        if t < tb:
            tb, j = t, i
        k += 1
    if tb < best:
        cos_inc = _circ_cos(ox, oy, ux, uy, circ, j, tb)
        best = tb
    return best, _npmin(cos_inc, 1.0)


# ---- the sector index: a broad phase for the beams ---------------------------------------------------
#
# Around a centre p0, directions are cut into _SECTORS sectors (by a monotone pseudo-angle, no
# trigonometry); sector s lists every obstacle that a ray starting within ``reach`` of p0, pointing
# into sector s, can meet within range. Beams read the list of their own direction only. The robot
# re-indexes when its centre has moved _SLACK_M from p0: turning on the spot never re-indexes.
# The bound: a ray from within ``reach`` of p0 meets an obstacle only in a direction from p0 to the
# obstacle grown by ``reach`` (a Minkowski sum): within asin((r + reach) / d) of a circle's centre,
# and between a segment's ends' directions widened by asin(reach / its distance). Each range gets
# one more sector on each side, far above rounding. A ray almost
# parallel to a segment has an ill-conditioned t (the reference may compute a hit far from the
# geometric one), so each segment is also listed, whatever its distance, in the sectors of its own
# two directions: every ray within a sector of parallel to it tests it exactly.

_SECTORS = 128  # a power of two: `& _WRAP` is the sector arithmetic modulo _SECTORS
_WRAP = _SECTORS - 1
_SLACK_M = 0.25
_MARGIN_M = 1e-6


def _pseudo(x: float, y: float) -> float:
    """A stand-in for atan2 in [0, 4) (one unit a quadrant), monotone in the angle, changing by at
    most one unit per radian."""
    if y >= 0.0:
        if x > 0.0:
            return y / (x + y)
        return 1.0 + (-x) / (y - x) if y - x > 0.0 else 0.0
    if x < 0.0:
        return 2.0 + (-y) / (-x - y)
    return 3.0 + x / (x - y)


def _sector(x: float, y: float) -> int:
    """The sector of direction (x, y); 0 for a NaN direction (every list misses a NaN ray alike)."""
    p = _pseudo(x, y)
    if not (p >= 0.0):
        return 0
    k = int(p * (_SECTORS / 4.0))
    return k if k < _SECTORS else _SECTORS - 1


def _turned(x: float, y: float, sin_b: float, cos_b: float) -> int:
    """The sector of direction (x, y) turned by the angle whose sine and cosine are given."""
    return _sector(x * cos_b - y * sin_b, y * cos_b + x * sin_b)


def _cone(tab: Any, cnt: Any, j: int, ax: float, ay: float, bx: float, by: float, sin_b: float) -> None:
    """List obstacle j in the sectors from direction (ax, ay) turned clockwise by asin(sin_b) <= 0.7
    counter-clockwise to (bx, by) turned counter-clockwise by it, one more sector on each side
    (the pseudo-angle is monotone, so the turned directions' sectors bound the cone; the extra
    sector is far above rounding)."""
    cos_b = math.sqrt(1.0 - sin_b * sin_b)
    lo, hi = _turned(ax, ay, -sin_b, cos_b), _turned(bx, by, sin_b, cos_b)
    _put(tab, cnt, j, lo - 1 + _SECTORS, ((hi - lo) & _WRAP) + 3)


def _put(tab: Any, cnt: Any, j: int, lo: int, n: int) -> None:
    """List obstacle j in n sectors from lo on (wrapping), once each."""
    if n >= _SECTORS:
        lo, n = 0, _SECTORS
    for q in range(n):
        s = (lo + q) & _WRAP
        c = cnt[s]
        if c == 0 or tab[s, c - 1] != j:
            tab[s, c] = j
            cnt[s] = c + 1


def _index(px: float, py: float, reach: float, rmax: float, segs: Any, circ: Any, tab: Any, cnt: Any) -> None:
    """Fill the sector index around (px, py) for rays starting within ``reach`` of it (see above)."""
    for s in range(_SECTORS):
        cnt[s] = 0
    lim = rmax * (1.0 + 1e-9) + reach + _MARGIN_M
    rr = reach + _MARGIN_M
    m = segs.shape[0]
    for i in range(m):
        ax, ay, ex, ey, il = segs[i, 0], segs[i, 1], segs[i, 2], segs[i, 3], segs[i, 4]
        wx, wy = px - ax, py - ay
        tt = _clip01((wx * ex + wy * ey) * (il * il))
        dmin = math.hypot(wx - tt * ex, wy - tt * ey)
        if not (dmin <= lim):
            if not (dmin > lim):
                _put(tab, cnt, i, 0, _SECTORS)  # NaN: list everywhere
        elif not (rr < 0.7 * dmin):
            _put(tab, cnt, i, 0, _SECTORS)
        else:
            ux, uy, vx, vy = ax - px, ay - py, ax + ex - px, ay + ey - py
            if ux * vy - uy * vx < 0.0:
                ux, uy, vx, vy = vx, vy, ux, uy
            _cone(tab, cnt, i, ux, uy, vx, vy, rr / dmin)
        _put(tab, cnt, i, _sector(ex, ey) - 2 + _SECTORS, 5)
        _put(tab, cnt, i, _sector(-ex, -ey) - 2 + _SECTORS, 5)
    for i in range(circ.shape[0]):
        wx, wy, r = circ[i, 0] - px, circ[i, 1] - py, circ[i, 2]
        d = math.hypot(wx, wy)
        if not (d - r <= lim):
            if not (d - r > lim):
                _put(tab, cnt, m + i, 0, _SECTORS)
        elif not (r + rr < 0.7 * d):
            _put(tab, cnt, m + i, 0, _SECTORS)
        else:
            _cone(tab, cnt, m + i, wx, wy, wx, wy, (r + rr) / d)


def _keep(dist: float, cos_inc: float, best: float, cos_crit: float, min_range: float, rmax: float) -> float:
    """The nearer of ``best`` and this echo, unless the echo is lost (glancing, ringing, beyond range)."""
    if (cos_inc < cos_crit) or (dist < min_range) or (dist > rmax):
        return best
    return dist if dist < best else best


def _inside(px: float, py: float, ox: float, oy: float, ux: float, uy: float, cos_a: float) -> tuple[float, bool]:
    dx, dy = px - ox, py - oy
    n = math.hypot(dx, dy)
    return n, (dx * ux + dy * uy) >= n * cos_a


def _echo_segment(i: int, ox: float, oy: float, ux: float, uy: float, segs: Any, son: Any, rmax: float, best: float) -> float:
    """``best`` and segment i's beam echoes (its closest point, its two ends, where inside the beam)."""
    cos_a, cos_crit, min_range = son[1], son[3], son[4]
    ax, ay, ex, ey, il = segs[i, 0], segs[i, 1], segs[i, 2], segs[i, 3], segs[i, 4]
    t = _clip01(((ox - ax) * ex + (oy - ay) * ey) * (il * il))
    n, ok = _inside(ax + t * ex, ay + t * ey, ox, oy, ux, uy, cos_a)
    if ok:
        best = _keep(n, 1.0, best, cos_crit, min_range, rmax)
    n, ok = _inside(ax, ay, ox, oy, ux, uy, cos_a)
    if ok:
        best = _keep(n, 1.0, best, cos_crit, min_range, rmax)
    n, ok = _inside(segs[i, 5], segs[i, 6], ox, oy, ux, uy, cos_a)
    if ok:
        best = _keep(n, 1.0, best, cos_crit, min_range, rmax)
    return best


def _echo_circle(i: int, ox: float, oy: float, ux: float, uy: float, circ: Any, son: Any, rmax: float, best: float) -> float:
    """``best`` and circle i's beam echo (its near side, where its centre is inside the beam)."""
    n, ok = _inside(circ[i, 0], circ[i, 1], ox, oy, ux, uy, son[1])
    if ok:
        return _keep(_npmax(n - circ[i, 2], 0.0), 1.0, best, son[3], son[4], rmax)
    return best


def _beam(
    ox: float, oy: float, ux: float, uy: float, segs: Any, circ: Any, son: Any, rmax: float, tab: Any, cnt: Any, seen: Any
) -> float:
    """The nearest echo that is not lost of one transducer's beam (inf for none): sonar.scan's minimum
    for an aperture (a single ray is ``scan``'s own loop).

    A beam reads the obstacles the sector index lists for the sectors its directions span, each
    once (``seen[j]`` holds the stamp of the last beam that read obstacle j, ``seen[-1]`` the current
    stamp); a beam wider than about 140 degrees reads every obstacle.
    """
    cos_crit, min_range = son[3], son[4]
    cos_a, sin_a = son[1], son[2]
    rx, ry = ux * cos_a + uy * sin_a, uy * cos_a - ux * sin_a  # the axis turned by -half aperture
    lx, ly = ux * cos_a - uy * sin_a, uy * cos_a + ux * sin_a  # and by +half aperture
    best = _INF
    m = segs.shape[0]
    lo = _sector(rx, ry)
    span = ((_sector(lx, ly) - lo) & _WRAP) + 3
    if cos_a > 0.35 and span < _SECTORS:
        stamp = seen[-1] + 1
        seen[-1] = stamp
        for q in range(span):
            s = (lo - 1 + _SECTORS + q) & _WRAP
            for k in range(cnt[s]):
                j = tab[s, k]
                if seen[j] == stamp:
                    continue
                seen[j] = stamp
                if j < m:
                    best = _echo_segment(j, ox, oy, ux, uy, segs, son, rmax, best)
                else:
                    best = _echo_circle(j - m, ox, oy, ux, uy, circ, son, rmax, best)
    else:
        for i in range(m):
            best = _echo_segment(i, ox, oy, ux, uy, segs, son, rmax, best)
        for i in range(circ.shape[0]):
            best = _echo_circle(i, ox, oy, ux, uy, circ, son, rmax, best)
    dist, ci = _ray_in(ox, oy, rx, ry, segs, circ, tab, cnt)
    best = _keep(dist, ci, best, cos_crit, min_range, rmax)
    dist, ci = _ray_in(ox, oy, lx, ly, segs, circ, tab, cnt)
    return _keep(dist, ci, best, cos_crit, min_range, rmax)


def scan(
    X: float,
    Y: float,
    c: float,
    s: float,
    segs: Any,
    circ: Any,
    mount: Any,
    son: Any,
    rmax: float,
    ring: float,
    rng: Any,
    out: Any,
    centre: Any,
    tab: Any,
    cnt: Any,
    seen: Any,
) -> None:
    """sonar.scan at (X, Y, th) into ``out[N]`` (c, s: cos and sin of th): mounts ``mount[N, 4]`` rows
    (x, y, cos delta, sin delta), ``ring`` the farthest mount from the body origin; ``seen`` the
    beams' scratch (see ``_beam``).

    The sector index ``tab``/``cnt`` around ``centre[0:2]`` (NaN: none yet) is rebuilt when the robot
    is more than _SLACK_M from it, so every beam origin lies within ``ring`` + _SLACK_M of its centre.
    """
    dx, dy = X - centre[0], Y - centre[1]
    if not (dx * dx + dy * dy <= _SLACK_M * _SLACK_M):
        centre[0], centre[1] = X, Y
        _index(X, Y, ring * (1.0 + 1e-9) + _SLACK_M + 1e-9, rmax, segs, circ, tab, cnt)
    n = mount.shape[0]
    if son[0] <= 0.0:
        # one ray a transducer: cast here rather than through _beam (a call that passes eleven arrays)
        cos_crit, min_range = son[3], son[4]
        for k in range(n):
            bx, by, bc, bs = mount[k, 0], mount[k, 1], mount[k, 2], mount[k, 3]
            dist, ci = _ray_in(X + c * bx - s * by, Y + s * bx + c * by, c * bc - s * bs, s * bc + c * bs, segs, circ, tab, cnt)
            out[k] = _keep(dist, ci, _INF, cos_crit, min_range, rmax)
    else:
        for k in range(n):
            bx, by, bc, bs = mount[k, 0], mount[k, 1], mount[k, 2], mount[k, 3]
            out[k] = _beam(
                X + c * bx - s * by, Y + s * bx + c * by, c * bc - s * bs, s * bc + c * bs, segs, circ, son, rmax, tab, cnt, seen
            )
    if son[8] > 0.0:
        # the reference draws n normals (noise on echoes only), then n uniforms for dropouts, then n for invalid readings
        for k in range(n):
            z = rng.normal(0.0, 1.0) * son[5]
            if out[k] < _INF:
                out[k] = _npmin(_npmax(out[k] + z, 0.0), rmax)
    for k in range(n):
        if not (out[k] < _INF):
            out[k] = rmax
    if son[8] > 0.0:
        for k in range(n):
            if rng.random() < son[6]:
                out[k] = rmax
        for k in range(n):
            if rng.random() < son[7]:
                out[k] = _NAN


# ---- footprint clearance and the swept contact -----------------------------------------------------


def _box_distance(bx: float, by: float, hx: float, hy: float) -> float:
    return math.hypot(_npmax(abs(bx) - hx, 0.0), _npmax(abs(by) - hy, 0.0))


def _cross_box(ax: float, ay: float, ex: float, ey: float, hx: float, hy: float) -> bool:
    ix, iy = 1.0 / ex, 1.0 / ey  # IEEE division (numba's error_model="numpy"): +-inf for a zero component
    tx1, tx2 = (-hx - ax) * ix, (hx - ax) * ix
    ty1, ty2 = (-hy - ay) * iy, (hy - ay) * iy
    enter = _npmax(_npmax(_npmin(tx1, tx2), _npmin(ty1, ty2)), 0.0)
    leave = _npmin(_npmin(_npmax(tx1, tx2), _npmax(ty1, ty2)), 1.0)
    return enter <= leave


def _clearance_of(
    x: float,
    y: float,
    th: float,
    segs: Any,
    seg_own: Any,
    sidx: Any,
    ns: int,
    circ: Any,
    circ_own: Any,
    cidx: Any,
    nc: int,
    every: bool,
    c: float,
    s: float,
    off: float,
    hx: float,
    hy: float,
) -> tuple[float, int]:
    """collision.clearance with solid=False over segment rows ``sidx[:ns]`` and circle rows
    ``cidx[:nc]`` (ascending), or over every row when ``every``; c, s are cos and sin of ``th``.

    An obstacle farther from the box centre than the best so far plus the half diagonal (with a
    margin far above rounding) cannot be the nearest, so its exact distance is not computed: the
    minimum and the first index attaining it are the reference's.
    """
    hd = math.sqrt(hx * hx + hy * hy)
    bcx, bcy = x + off * c, y + off * s
    best, owner = _INF, -1
    if ns:
        db, jb = _INF, 0
        for k in range(ns):
            i = k if every else sidx[k]
            wex, wey = segs[i, 2], segs[i, 3]
            if db < _INF:
                px, py = bcx - segs[i, 0], bcy - segs[i, 1]
                tt = _clip01((px * wex + py * wey) * (segs[i, 4] * segs[i, 4]))
                qx, qy = px - tt * wex, py - tt * wey
                lim = (db + hd) * (1.0 + 1e-9) + 1e-9
                if qx * qx + qy * qy > lim * lim:
                    continue
            dx, dy = segs[i, 0] - x, segs[i, 1] - y
            ax, ay = c * dx + s * dy - off, c * dy - s * dx
            ex, ey = c * wex + s * wey, c * wey - s * wex
            corner = _INF
            for sx, sy in ((-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)):
                cx, cy = sx * hx, sy * hy
                sp = _clip01(((cx - ax) * ex + (cy - ay) * ey) / (ex * ex + ey * ey))
                corner = _npmin(corner, math.hypot(cx - ax - sp * ex, cy - ay - sp * ey))
            d = _npmin(_npmin(_box_distance(ax, ay, hx, hy), _box_distance(ax + ex, ay + ey, hx, hy)), corner)
            if _cross_box(ax, ay, ex, ey, hx, hy):
                d = 0.0
            if d != d:  # np.argmin stops at the first NaN
                db, jb = d, i
                break
            if d < db:
                db, jb = d, i
        best, owner = db, seg_own[jb]
    if nc:
        db, jb = _INF, 0
        for k in range(nc):
            i = k if every else cidx[k]
            dx, dy = circ[i, 0] - x, circ[i, 1] - y
            cap = db if db < best else best
            if cap < _INF:
                ux, uy = circ[i, 0] - bcx, circ[i, 1] - bcy
                lim = (cap + circ[i, 2] + hd) * (1.0 + 1e-9) + 1e-9
                if ux * ux + uy * uy > lim * lim:
                    continue
            qx, qy = c * dx + s * dy - off, c * dy - s * dx
            d = _npmax(_box_distance(qx, qy, hx, hy) - circ[i, 2], 0.0)
            if d != d:
                db, jb = d, i
                break
            if d < db:
                db, jb = d, i
        if db < best:
            best, owner = db, circ_own[jb]
    return best, owner


def clearance(
    x: float, y: float, th: float, segs: Any, seg_own: Any, circ: Any, circ_own: Any, off: float, hx: float, hy: float
) -> tuple[float, int]:
    """collision.clearance with solid=False: (distance, obstacle index), (inf, -1) in an empty world."""
    m, n = segs.shape[0], circ.shape[0]
    c, s = math.cos(th), math.sin(th)
    return _clearance_of(x, y, th, segs, seg_own, seg_own, m, circ, circ_own, circ_own, n, True, c, s, off, hx, hy)


_NEAR_M = 0.3  # the clearance cache keeps obstacles this much beyond the nearest one (plus a box diagonal)


def _near(bx: float, by: float, hd: float, segs: Any, circ: Any, near: Any, lbs: Any, state: Any) -> None:
    """Rebuild the clearance cache around box centre (bx, by): ``near`` lists the segment rows, then
    the circle rows, whose distance from the centre is within _NEAR_M plus a box diagonal of the
    nearest; ``state`` = (centre x, y, least distance of an obstacle left out, segments, circles)."""
    m, n = segs.shape[0], circ.shape[0]
    low = _INF
    bad = False
    for i in range(m):
        ax, ay, ex, ey, il = segs[i, 0], segs[i, 1], segs[i, 2], segs[i, 3], segs[i, 4]
        wx, wy = bx - ax, by - ay
        tt = _clip01((wx * ex + wy * ey) * (il * il))
        lbs[i] = math.hypot(wx - tt * ex, wy - tt * ey)
    for i in range(n):
        lbs[m + i] = math.hypot(circ[i, 0] - bx, circ[i, 1] - by) - circ[i, 2]
    for j in range(m + n):
        if lbs[j] != lbs[j]:
            bad = True
        elif lbs[j] < low:
            low = lbs[j]
    keep = low + 2.0 * hd + _NEAR_M
    out = _INF
    ks, kc = 0, 0
    for j in range(m + n):
        if lbs[j] <= keep:
            if j < m:
                near[ks] = j
                ks += 1
            else:
                near[m + kc] = j - m
                kc += 1
        elif lbs[j] < out:
            out = lbs[j]
    state[0], state[1], state[2], state[3], state[4] = bx, by, -_INF if bad else out, ks, kc


def near_clearance(
    x: float,
    y: float,
    th: float,
    c: float,
    s: float,
    segs: Any,
    seg_own: Any,
    circ: Any,
    circ_own: Any,
    off: float,
    hx: float,
    hy: float,
    near: Any,
    lbs: Any,
    state: Any,
) -> tuple[float, int]:
    """``clearance`` through the cache of nearby obstacles (``_near``): an obstacle left out is at
    least its distance from the cache's centre, less the centre's move and a half diagonal, from
    the box, so a nearer result over the cached ones is the reference's (minimum and first index).
    The cache is rebuilt when that cannot be shown, and every obstacle read when even then not.
    c, s are cos and sin of ``th``."""
    hd = math.sqrt(hx * hx + hy * hy)
    bx, by = x + off * c, y + off * s
    m = segs.shape[0]
    for attempt in range(2):
        moved = math.hypot(bx - state[0], by - state[1])
        bound = state[2] - moved - hd - _MARGIN_M * (1.0 + abs(state[2]))
        ns, nc = int(state[3]), int(state[4])
        best, owner = _clearance_of(x, y, th, segs, seg_own, near, ns, circ, circ_own, near[m:], nc, False, c, s, off, hx, hy)
        if best < bound:
            return best, owner
        if attempt == 0:
            _near(bx, by, hd, segs, circ, near, lbs, state)
    return _clearance_of(x, y, th, segs, seg_own, seg_own, m, circ, circ_own, circ_own, circ.shape[0], True, c, s, off, hx, hy)


def arc(x: float, y: float, th: float, v: float, w: float, t: float) -> tuple[float, float, float]:
    """kinematics.arc_pose."""
    half = 0.5 * w * t
    chord = v * t * (math.sin(half) / half if half != 0.0 else 1.0)
    mid = th + half
    return x + chord * math.cos(mid), y + chord * math.sin(mid), th + w * t


def first_contact(
    x: float,
    y: float,
    th: float,
    v: float,
    w: float,
    period: float,
    c_start: float,
    c_end: float,
    tol: float,
    world: tuple[Any, Any, Any, Any],
    fp: Any,
    max_evals: int,
    stack: Any,
) -> tuple[int, float, float, float, float, int]:
    """collision.first_contact: (status, t, x, y, th, obstacle); status 0 clear, 1 contact,
    2 NaN clearance at the ends, 3 evaluation budget spent or NaN inside (t then holds tm, x the clearance).
    ``stack[_STACK, 4]`` is the search's scratch (intervals still to certify)."""
    segs, seg_own, circ, circ_own = world
    off, hx, hy, reach = fp[0], fp[1], fp[2], fp[3]
    if c_start != c_start or c_end != c_end:
        return 2, 0.0, 0.0, 0.0, 0.0, -1
    if c_start <= tol:
        return 1, 0.0, x, y, th, clearance(x, y, th, segs, seg_own, circ, circ_own, off, hx, hy)[1]
    lip = abs(v) + abs(w) * reach
    if (c_start + c_end - lip * period) / 2.0 > tol:
        return 0, 0.0, 0.0, 0.0, 0.0, -1
    status, bt, bx, by, bth, bo = 0, 0.0, 0.0, 0.0, 0.0, -1
    if c_end <= tol:
        bx, by, bth = arc(x, y, th, v, w, period)
        status, bt, bo = 1, period, clearance(bx, by, bth, segs, seg_own, circ, circ_own, off, hx, hy)[1]
    stack[0, 0], stack[0, 1], stack[0, 2], stack[0, 3] = 0.0, c_start, period, c_end
    top = 1
    evaluations = 0
    while top:
        top -= 1
        ta, ca, tb, cb = stack[top, 0], stack[top, 1], stack[top, 2], stack[top, 3]
        if (ca + cb - lip * (tb - ta)) / 2.0 > tol or tb - ta < _MIN_DT_S:
            continue
        tm = 0.5 * (ta + tb)
        px, py, pth = arc(x, y, th, v, w, tm)
        cm, om = clearance(px, py, pth, segs, seg_own, circ, circ_own, off, hx, hy)
        evaluations += 1
        if evaluations > max_evals or cm != cm:
            return 3, tm, cm, 0.0, 0.0, -1
        if cm <= tol:
            status, bt, bx, by, bth, bo = 1, tm, px, py, pth, om
            stack[0, 0], stack[0, 1], stack[0, 2], stack[0, 3] = ta, ca, tm, cm
            top = 1
            continue
        stack[top, 0], stack[top, 1], stack[top, 2], stack[top, 3] = tm, cm, tb, cb
        stack[top + 1, 0], stack[top + 1, 1], stack[top + 1, 2], stack[top + 1, 3] = ta, ca, tm, cm
        top += 2
    return status, bt, bx, by, bth, bo


# ---- the episode -------------------------------------------------------------------------------------


def _same(a: float, b: float) -> bool:
    """Whether two doubles are the same bits (NaN never is: its pose is computed afresh)."""
    return a == b and math.copysign(1.0, a) == math.copysign(1.0, b)


def _wrap_angle(a: float) -> float:
    u = a + math.pi
    # u % 2pi is u itself on [0, 2pi) (fmod is exact), so the remainder is taken only outside it
    w = (u if (u >= 0.0) & (u < 2 * math.pi) else u % (2 * math.pi)) - math.pi
    return math.pi if w == -math.pi else w


def episode(
    x0: float,
    y0: float,
    th0: float,
    c0: float,
    gx: float,
    gy: float,
    world: tuple[Any, Any, Any, Any],
    mount: Any,
    son: Any,
    cfg: Any,
    lim: Any,
    codes: Any,
    rng: Any,
    poses: Any,
    clear: Any,
    cmds: Any,
    leaves: Any,
    reads: Any,
    record: bool,
) -> tuple[int, int, float, float, float, float, float, int, float, int, float, float, float, float, int, float]:
    """episode.run_episode's loop. ``c0`` the start's clearance (NaN: computed here, for a world
    without polygons); ``cfg`` = (rmax, goal_tol, dt, offset, half length, half width,
    reach, contact tol); ``lim`` = (last tick, stall ticks, still v, still omega, window ticks,
    progress m, max evaluations); ``codes[leaf]`` the state code of each leaf.

    Returns (outcome 0 reached 1 collision 2 deadlock 3 timeout 4 contact-search error 5 the start
    touches obstacle (its index in the obstacle slot), ticks run,
    t_end, final x, y, th, min clearance, last leaf, monitor best, why (deadlock: 1 stall 2 no
    progress; error: first_contact's status), contact t, x, y, th, obstacle (an error: its t and
    clearance in t, x), stagnation seconds) and, with
    ``record``, fills the per-tick arrays (one row per tick plus the final one for poses and clear).
    """
    segs, seg_own, circ, circ_own = world
    rmax, goal_tol, dt, tol = cfg[0], cfg[1], cfg[2], cfg[7]
    if c0 != c0:
        c0, touched = clearance(x0, y0, th0, segs, seg_own, circ, circ_own, cfg[3], cfg[4], cfg[5])
        if c0 <= tol:
            return 5, 0, 0.0, x0, y0, th0, c0, -1, 0.0, 0, 0.0, 0.0, 0.0, 0.0, touched, 0.0
    fp = cfg[3:7]
    last, stall_ticks, still_v, still_w = int(lim[0]), int(lim[1]), lim[2], lim[3]
    window_ticks, progress_m, max_evals = int(lim[4]), lim[5], int(lim[6])
    n = mount.shape[0]
    d = np.empty(n)
    centre = np.full(2, _NAN)
    stack = np.empty((_STACK, 4))
    near = np.empty(segs.shape[0] + circ.shape[0], dtype=np.int64)
    lbs = np.empty(segs.shape[0] + circ.shape[0])
    cstate = np.array([_NAN, _NAN, -_INF, 0.0, 0.0])
    tab = np.empty((_SECTORS, segs.shape[0] + circ.shape[0]), dtype=np.int64)
    cnt = np.zeros(_SECTORS, dtype=np.int64)
    seen = np.zeros(segs.shape[0] + circ.shape[0] + 1, dtype=np.int64)
    mem = initial_memory()
    ring = 0.0
    for k in range(n):
        ring = max(ring, math.hypot(mount[k, 0], mount[k, 1]))
    x, y, th, c = x0, y0, th0, c0
    cos_th, sin_th = math.cos(th), math.sin(th)
    min_c = c0
    if record:
        poses[0, 0], poses[0, 1], poses[0, 2], clear[0] = x, y, th, c
    still = 0
    held = False  # whether the pose is bit for bit the last tick's (then it has its scan and bearing)
    xi, v, w = 0.0, 0.0, 0.0
    best = math.hypot(gx - x0, gy - y0)
    anchor_rho, anchor_tick, longest = best, 0, 0
    outcome, why, t_end, leaf, k_run = 3, 0, 0.0, -1, 0
    ct, cx, cy, cth, cobs = 0.0, 0.0, 0.0, 0.0, -1
    for k in range(last + 1):
        t = k * dt
        rho = math.hypot(gx - x, gy - y)
        if rho <= goal_tol:
            outcome, t_end, ct = 0, t, rho  # a reached episode returns its rho in the contact-time slot
            break
        if k == last:
            t_end = t
            break
        if not held:
            xi = _wrap_angle(_wrap_angle(math.atan2(gy - y, gx - x)) - th)
        if not (held and son[8] <= 0.0):  # a sonar that draws nothing reads a held pose as it did
            scan(x, y, cos_th, sin_th, segs, circ, mount, son, rmax, ring, rng, d, centre, tab, cnt, seen)
        if not (held and son[8] <= 0.0 and mem.shape[0] == 0):  # and a memoryless pipeline decides them as it did
            r = decide(d, rho, xi, mem)
            leaf, v, w = r[0], r[3][0], r[3][1]
        if record:
            cmds[k, 0], cmds[k, 1], leaves[k] = v, w, leaf
            for i in range(n):
                reads[k, i] = d[i]
        k_run = k + 1
        nx, ny, nth = arc(x, y, th, v, w, dt)
        held = _same(nx, x) and _same(ny, y) and _same(nth, th)
        if held:  # standing still (Pause): the clearance, scan and bearing are functions of the pose
            nct, nst, c_next = cos_th, sin_th, c
        else:
            nct, nst = math.cos(nth), math.sin(nth)  # shared by the clearance and the next tick's scan
            c_next = near_clearance(nx, ny, nth, nct, nst, segs, seg_own, circ, circ_own, fp[0], fp[1], fp[2], near, lbs, cstate)[
                0
            ]
        status, ht, hx, hy, hth, hob = first_contact(x, y, th, v, w, dt, c, c_next, tol, world, fp, max_evals, stack)
        if status >= 2:
            outcome, ct, cx = 4, ht, hx
            why = status
            break
        if status == 1:
            outcome = 1
            ct, cx, cy, cth, cobs = t + ht, hx, hy, hth, hob
            t_end = ct
            x, y, th = hx, hy, hth
            if 0.0 < min_c:
                min_c = 0.0
            if record:
                poses[k + 1, 0], poses[k + 1, 1], poses[k + 1, 2], clear[k + 1] = x, y, th, 0.0
            break
        x, y, th, c, cos_th, sin_th = nx, ny, nth, c_next, nct, nst
        if c < min_c:
            min_c = c
        if record:
            poses[k + 1, 0], poses[k + 1, 1], poses[k + 1, 2], clear[k + 1] = x, y, th, c
        still = still + 1 if (abs(v) <= still_v and abs(w) <= still_w) else 0
        if rho < best:
            best = rho
        if best <= anchor_rho - progress_m:
            anchor_rho, anchor_tick = best, k
        if k - anchor_tick > longest:
            longest = k - anchor_tick
        if stall_ticks and still >= stall_ticks:
            outcome, why, t_end = 2, 1, (k + 1) * dt
            break
        if k - anchor_tick >= window_ticks:
            outcome, why, t_end = 2, 2, (k + 1) * dt
            break
    return outcome, k_run, t_end, x, y, th, min_c, leaf, best, why, ct, cx, cy, cth, cobs, longest * dt


def episode_of(
    x0: float,
    y0: float,
    th0: float,
    c0: float,
    gx: float,
    gy: float,
    world: tuple[Any, Any, Any, Any],
    mount: Any,
    son: Any,
    cfg: Any,
    lim: Any,
    codes: Any,
    rngs: Any,
    poses: Any,
    clear: Any,
    cmds: Any,
    leaves: Any,
    reads: Any,
    record: bool,
) -> tuple[int, int, float, float, float, float, float, int, float, int, float, float, float, float, int, float]:
    """``episode`` with the generator ``rngs[0]`` of a typed list: the dispatcher types a list by
    its tag, a bare Generator argument through a slow path (about 30 us a call)."""
    return episode(
        x0, y0, th0, c0, gx, gy, world, mount, son, cfg, lim, codes, rngs[0], poses, clear, cmds, leaves, reads, record
    )


def batch(
    x0: Any,
    c0: Any,
    goals: Any,
    seg_all: Any,
    seg_own_all: Any,
    seg_off: Any,
    circ_all: Any,
    circ_own_all: Any,
    circ_off: Any,
    mount: Any,
    son: Any,
    cfg: Any,
    lim: Any,
    codes: Any,
    rngs: Any,
    out: Any,
) -> None:
    """Many episodes in one call, no per-tick records: episode e uses rows seg_off[e]:seg_off[e+1]
    and circ_off[e]:circ_off[e+1] of the packed worlds and generator rngs[e]; row e of
    ``out[E, 16]`` receives episode()'s summary."""
    dummy2 = np.empty((1, 2))
    dummy3 = np.empty((1, 3))
    dummy1 = np.empty(1)
    leaves = np.empty(1, dtype=np.int64)
    reads = np.empty((1, 1))
    for e in range(x0.shape[0]):
        world = (
            seg_all[seg_off[e] : seg_off[e + 1]],
            seg_own_all[seg_off[e] : seg_off[e + 1]],
            circ_all[circ_off[e] : circ_off[e + 1]],
            circ_own_all[circ_off[e] : circ_off[e + 1]],
        )
        r = episode(
            x0[e, 0], x0[e, 1], x0[e, 2], c0[e], goals[e, 0], goals[e, 1], world, mount, son, cfg, lim, codes, rngs[e],
            dummy3, dummy1, dummy2, leaves, reads, False,
        )  # fmt: skip
        out[e, 0], out[e, 1], out[e, 2], out[e, 3], out[e, 4], out[e, 5], out[e, 6], out[e, 7] = r[:8]
        out[e, 8], out[e, 9], out[e, 10], out[e, 11], out[e, 12], out[e, 13], out[e, 14], out[e, 15] = r[8:]


def ray_kernel(x: Any, segs: Any, circ: Any, mount: Any, out: Any) -> None:
    """The bare ray-cast kernel of the benchmarks: every sensor's ray from every pose x[B, 3], each
    against every obstacle (no broad phase)."""
    for b in range(x.shape[0]):
        c, s = math.cos(x[b, 2]), math.sin(x[b, 2])
        for k in range(mount.shape[0]):
            bx, by, bc, bs = mount[k, 0], mount[k, 1], mount[k, 2], mount[k, 3]
            ox, oy = x[b, 0] + c * bx - s * by, x[b, 1] + s * bx + c * by
            out[b, k] = _ray(ox, oy, c * bc - s * bs, s * bc + c * bs, segs, circ)[0]


def ray_track(
    x: Any, segs: Any, circ: Any, mount: Any, rmax: float, ring: float, out: Any, centre: Any, tab: Any, cnt: Any
) -> None:
    """The benchmarks' indexed ray-cast kernel: every sensor's ray from each pose x[B, 3] in turn (a
    trajectory), through the sector index the way the loop casts (rebuilt when the robot has moved
    _SLACK_M from its centre)."""
    for b in range(x.shape[0]):
        X, Y = x[b, 0], x[b, 1]
        dx, dy = X - centre[0], Y - centre[1]
        if not (dx * dx + dy * dy <= _SLACK_M * _SLACK_M):
            centre[0], centre[1] = X, Y
            _index(X, Y, ring * (1.0 + 1e-9) + _SLACK_M + 1e-9, rmax, segs, circ, tab, cnt)
        c, s = math.cos(x[b, 2]), math.sin(x[b, 2])
        for k in range(mount.shape[0]):
            bx, by, bc, bs = mount[k, 0], mount[k, 1], mount[k, 2], mount[k, 3]
            ox, oy = X + c * bx - s * by, Y + s * bx + c * by
            out[b, k] = _ray_in(ox, oy, c * bc - s * bs, s * bc + c * bs, segs, circ, tab, cnt)[0]


#: The functions that allocate arrays, so need numba's reference counting; the others are compiled
#: without it (each array handed to a counted function costs atomic increments, about half a beam's time).
ALLOCATING = ("episode", "episode_of", "batch", "initial_memory")

#: The functions the generated module compiles (every function above, and the pipeline's ``run``).
KERNELS = (
    "_sqrt", "_div", "_tan", "_cos", "_sin", "_atan2", "run", "initial_memory", "decide", "_npmin", "_npmax", "_clip01",
    "_seg_t", "_circ_t",
    "_seg_cos", "_circ_cos", "_ray", "_ray_in", "_pseudo", "_sector", "_turned", "_put", "_cone", "_index", "_keep", "_inside",
    "_echo_segment", "_echo_circle", "_beam", "scan", "_box_distance", "_cross_box", "_clearance_of", "clearance",
    "_near", "near_clearance", "arc", "first_contact",
    "_same", "_wrap_angle", "episode", "episode_of", "batch", "ray_kernel", "ray_track",
)  # fmt: skip
