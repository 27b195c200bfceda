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


_FAR = 2.0**900  # |n| * _FAR >= |d| keeps n / d away from underflow, so its sign is n's sign times d's


def _ray(ox: float, oy: float, ux: float, uy: float, segs: Any, circ: Any, rmax: float) -> tuple[float, float]:
    """World.ray_cast for one ray: (distance or inf, |cos| of the incidence), where only a hit
    within ``rmax`` matters (every caller loses a farther echo; a farther nearest hit may be
    replaced by another farther one or inf).

    Obstacles are skipped without dividing when the reference's test would fail anyway (behind the
    ray, off the wall's ends, beyond range, by sign and magnitude arguments that are exact in IEEE
    arithmetic), so every hit within range is the reference's to the bit.
    """
    best = _INF
    cos_inc = 1.0
    far = rmax * (1.0 + 1e-9)
    m = segs.shape[0]
    if m:
        j = 0
        tb = _INF
        for i in range(m):
            ax, ay, ex, ey = segs[i, 0], segs[i, 1], segs[i, 2], segs[i, 3]
            denom = ux * ey - uy * ex
            wx, wy = ax - ox, ay - oy
            nt = wx * ey - wy * ex
            ns = wx * uy - wy * ux
            if denom == 0.0:
                continue  # s = ns / 0 is +-inf or NaN: never in [0, 1]
            an, asn, ad = (nt, ns, denom) if denom > 0.0 else (-nt, -ns, -denom)
            if (an < 0.0 and -an * _FAR >= ad) or (asn < 0.0 and -asn * _FAR >= ad) or asn > 2.0 * ad or an > far * ad:
                continue  # t < 0, s < 0, s > 1 or t > rmax
            t = nt / denom
            s = ns / denom
            if not ((t >= 0.0) and (s >= 0.0) and (s <= 1.0)):
                continue
            if t < tb:
                tb, j = t, i
        best = tb
        if best < _INF:
            ax, ay, ex, ey = segs[j, 0], segs[j, 1], segs[j, 2], segs[j, 3]
            cos_inc = abs(ux * ey - uy * ex) * segs[j, 4]
    c = circ.shape[0]
    if c:
        j = 0
        tb = _INF
        for i in range(c):
            qx, qy = ox - circ[i, 0], oy - circ[i, 1]
            b = ux * qx + uy * qy
            r = circ[i, 2]
            cc = qx * qx + qy * qy - r * r
            if cc <= 0.0:
                t = 0.0
            else:
                if b > 0.0 or -b > far + r:
                    continue  # outside and moving away (t < 0), or every point beyond rmax
                disc = b * b - cc
                if not (disc >= 0.0):
                    continue
                t = -b - math.sqrt(disc)
                if not (t >= 0.0):
                    continue
            if t < tb:
                tb, j = t, i
        if tb < best:
            qx, qy = ox - circ[j, 0], oy - circ[j, 1]
            nx = qx + tb * ux
            ny = qy + tb * uy
            cos_inc = abs(ux * nx + uy * ny) / circ[j, 2] if tb > 0.0 else 1.0
            best = tb
    return best, _npmin(cos_inc, 1.0)


def _keep(dist: float, cos_inc: float, best: float, cos_crit: float, min_range: float, rmax: float) -> float:
    """The nearer of ``best`` and this echo, unless the echo is lost (glancing, ringing, beyond range)."""
    if (cos_inc < cos_crit) or (dist < min_range) or (dist > rmax):
        return best
    return dist if dist < best else best


def _inside(px: float, py: float, ox: float, oy: float, ux: float, uy: float, cos_a: float) -> tuple[float, bool]:
    dx, dy = px - ox, py - oy
    n = math.hypot(dx, dy)
    return n, (dx * ux + dy * uy) >= n * cos_a


def _beam(ox: float, oy: float, ux: float, uy: float, segs: Any, circ: Any, son: Any, rmax: float) -> float:
    """The nearest echo that is not lost of one transducer (inf for none): sonar.scan's minimum."""
    cos_crit, min_range = son[3], son[4]
    if son[0] <= 0.0:
        dist, ci = _ray(ox, oy, ux, uy, segs, circ, rmax)
        return _keep(dist, ci, _INF, cos_crit, min_range, rmax)
    cos_a, sin_a = son[1], son[2]
    best = _INF
    for i in range(circ.shape[0]):
        n, ok = _inside(circ[i, 0], circ[i, 1], ox, oy, ux, uy, cos_a)
        if ok:
            best = _keep(_npmax(n - circ[i, 2], 0.0), 1.0, best, cos_crit, min_range, rmax)
    for i in range(segs.shape[0]):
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
    dist, ci = _ray(ox, oy, ux * cos_a + uy * sin_a, uy * cos_a - ux * sin_a, segs, circ, rmax)
    best = _keep(dist, ci, best, cos_crit, min_range, rmax)
    dist, ci = _ray(ox, oy, ux * cos_a - uy * sin_a, uy * cos_a + ux * sin_a, segs, circ, rmax)
    return _keep(dist, ci, best, cos_crit, min_range, rmax)


def scan(
    X: float,
    Y: float,
    th: float,
    segs: Any,
    circ: Any,
    mount: Any,
    son: Any,
    rmax: float,
    ring: float,
    rng: Any,
    out: Any,
    near_segs: Any,
    near_circ: Any,
) -> None:
    """sonar.scan at (X, Y, th) into ``out[N]``: mounts ``mount[N, 4]`` rows (x, y, cos delta, sin delta).

    Only obstacles within ``rmax`` plus the ring radius ``ring`` of the robot (copied, in order, into
    the scratch ``near_*`` arrays) can give an echo that is not lost, so the beams see only those.
    """
    c, s = math.cos(th), math.sin(th)
    n = mount.shape[0]
    ks = 0
    lim = (rmax + ring) * (1.0 + 1e-9) + 1e-9
    for i in range(segs.shape[0]):
        px, py = X - segs[i, 0], Y - segs[i, 1]
        tt = _clip01((px * segs[i, 2] + py * segs[i, 3]) * (segs[i, 4] * segs[i, 4]))
        qx, qy = px - tt * segs[i, 2], py - tt * segs[i, 3]
        if qx * qx + qy * qy <= lim * lim or not (qx * qx + qy * qy < _INF):
            near_segs[ks, :] = segs[i, :]
            ks += 1
    kc = 0
    for i in range(circ.shape[0]):
        dx, dy = circ[i, 0] - X, circ[i, 1] - Y
        lc = lim + circ[i, 2] * (1.0 + 1e-9)
        if dx * dx + dy * dy <= lc * lc or not (dx * dx + dy * dy < _INF):
            near_circ[kc, :] = circ[i, :]
            kc += 1
    sg, cr = near_segs[:ks], near_circ[:kc]
    for k in range(n):
        bx, by, bc, bs = mount[k, 0], mount[k, 1], mount[k, 2], mount[k, 3]
        out[k] = _beam(X + c * bx - s * by, Y + s * bx + c * by, c * bc - s * bs, s * bc + c * bs, sg, cr, son, rmax)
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


def clearance(
    x: float, y: float, th: float, segs: Any, seg_own: Any, circ: Any, circ_own: Any, off: float, hx: float, hy: float
) -> tuple[float, int]:
    """collision.clearance with solid=False: (distance, obstacle index), (inf, -1) in an empty world.

    An obstacle farther from the box centre than the best so far plus the half diagonal (with a
    margin far above rounding) cannot be the nearest, so its exact distance is not computed: the
    minimum and the first index attaining it are the reference's.
    """
    c, s = math.cos(th), math.sin(th)
    hd = math.sqrt(hx * hx + hy * hy)
    bcx, bcy = x + off * c, y + off * s
    best, owner = _INF, -1
    m = segs.shape[0]
    if m:
        db, jb = _INF, 0
        for i in range(m):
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
    n = circ.shape[0]
    if n:
        db, jb = _INF, 0
        for i in range(n):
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
) -> tuple[int, float, float, float, float, int]:
    """collision.first_contact: (status, t, x, y, th, obstacle); status 0 clear, 1 contact,
    2 NaN clearance at the ends, 3 evaluation budget spent or NaN inside (t then holds tm, x the clearance)."""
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
    stack = np.empty((_STACK, 4))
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


def _wrap_angle(a: float) -> float:
    w = (a + math.pi) % (2 * math.pi) - math.pi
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
    """episode.run_episode's loop. ``cfg`` = (rmax, goal_tol, dt, offset, half length, half width,
    reach, contact tol); ``lim`` = (last tick, stall ticks, still v, still omega, window ticks,
    progress m, max evaluations); ``codes[leaf]`` the state code of each leaf.

    Returns (outcome 0 reached 1 collision 2 deadlock 3 timeout 4 contact-search error, ticks run,
    t_end, final x, y, th, min clearance, last leaf, monitor best, why (deadlock: 1 stall 2 no
    progress; error: first_contact's status), contact t, x, y, th, obstacle (an error: its t and
    clearance in t, x), stagnation seconds) and, with
    ``record``, fills the per-tick arrays (one row per tick plus the final one for poses and clear).
    """
    segs, seg_own, circ, circ_own = world
    rmax, goal_tol, dt, tol = cfg[0], cfg[1], cfg[2], cfg[7]
    fp = cfg[3:7]
    last, stall_ticks, still_v, still_w = int(lim[0]), int(lim[1]), lim[2], lim[3]
    window_ticks, progress_m, max_evals = int(lim[4]), lim[5], int(lim[6])
    n = mount.shape[0]
    d = np.empty(n)
    near_segs, near_circ = np.empty_like(segs), np.empty_like(circ)
    mem = initial_memory()
    ring = 0.0
    for k in range(n):
        ring = max(ring, math.hypot(mount[k, 0], mount[k, 1]))
    x, y, th, c = x0, y0, th0, c0
    min_c = c0
    if record:
        poses[0, 0], poses[0, 1], poses[0, 2], clear[0] = x, y, th, c
    still = 0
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
        scan(x, y, th, segs, circ, mount, son, rmax, ring, rng, d, near_segs, near_circ)
        xi = _wrap_angle(_wrap_angle(math.atan2(gy - y, gx - x)) - th)
        r = decide(d, rho, xi, mem)
        leaf = r[0]
        v, w = r[3][0], r[3][1]
        if record:
            cmds[k, 0], cmds[k, 1], leaves[k] = v, w, leaf
            for i in range(n):
                reads[k, i] = d[i]
        k_run = k + 1
        nx, ny, nth = arc(x, y, th, v, w, dt)
        c_next = clearance(nx, ny, nth, segs, seg_own, circ, circ_own, fp[0], fp[1], fp[2])[0]
        status, ht, hx, hy, hth, hob = first_contact(x, y, th, v, w, dt, c, c_next, tol, world, fp, max_evals)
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
        x, y, th, c = nx, ny, nth, c_next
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


def ray_kernel(x: Any, segs: Any, circ: Any, mount: Any, rmax: float, out: Any) -> None:
    """The bare ray-cast kernel of the benchmarks: every sensor's ray from every pose x[B, 3]."""
    for b in range(x.shape[0]):
        c, s = math.cos(x[b, 2]), math.sin(x[b, 2])
        for k in range(mount.shape[0]):
            bx, by, bc, bs = mount[k, 0], mount[k, 1], mount[k, 2], mount[k, 3]
            ox, oy = x[b, 0] + c * bx - s * by, x[b, 1] + s * bx + c * by
            out[b, k] = _ray(ox, oy, c * bc - s * bs, s * bc + c * bs, segs, circ, rmax)[0]


#: The functions the generated module compiles (every function above, and the pipeline's ``run``).
KERNELS = (
    "_sqrt", "_div", "_tan", "_cos", "_sin", "_atan2", "run", "initial_memory", "decide",
    "_npmin", "_npmax", "_clip01", "_ray", "_keep",
    "_inside", "_beam", "scan", "_box_distance", "_cross_box", "clearance", "arc", "first_contact",
    "_wrap_angle", "episode", "batch", "ray_kernel",
)  # fmt: skip
