"""The batched closed loop in numpy, for machines without numba: many episodes advance in lockstep.

The heavy parts, sonar casting and footprint clearance, run once per tick for every active
episode on padded [episode, sensor, obstacle] arrays with the reference's element formulas
(``World.ray_cast``, ``World.sector_cast``, ``collision.clearance``), so each episode's values are
the reference's to the bit; the scalar parts (the generated decision, the arc, the swept contact
search when the cheap certificate fails, the deadlock monitor) call the reference's own functions
per episode. The result is ``nav_impl.fast.loop.BatchResult``, row for row ``run_episode``'s.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from nav_impl.controller import Controller
from nav_impl.fast.loop import BatchResult
from nav_impl.sim.collision import Footprint, clearance, first_contact
from nav_impl.sim.deadlock import DeadlockMonitor, Limits, ticks
from nav_impl.sim.episode import OUTCOMES, goal_polar_scalar
from nav_impl.sim.kinematics import Pose, arc_pose, point_speed_bound, wrap
from nav_impl.sim.sonar import SonarModel, _mounts
from nav_impl.sim.world import Array, World
from spec.errors import InputError

Mask = NDArray[np.bool_]


@dataclass(frozen=True)
class _Padded:
    """Every episode's world padded to the largest: segments [E, M] columns, circles [E, C] columns,
    owners, and which entries are real."""

    ax: Array
    ay: Array
    ex: Array
    ey: Array
    inv_len: Array
    bx: Array
    by: Array
    seg_own: NDArray[np.int64]
    seg_ok: Mask
    cx: Array
    cy: Array
    r: Array
    circ_own: NDArray[np.int64]
    circ_ok: Mask

    @staticmethod
    def of(worlds: Sequence[World]) -> _Padded:
        e = len(worlds)
        m = max([w.segments.shape[0] for w in worlds] + [1])
        c = max([w.circles.shape[0] for w in worlds] + [1])
        seg = np.zeros((7, e, m))
        seg[2:5] = 1.0  # a harmless unit direction where there is no segment (masked anyway)
        seg_own = np.full((e, m), -1, dtype=np.int64)
        seg_ok = np.zeros((e, m), dtype=bool)
        cir = np.zeros((3, e, c))
        circ_own = np.full((e, c), -1, dtype=np.int64)
        circ_ok = np.zeros((e, c), dtype=bool)
        for i, w in enumerate(worlds):
            k = w.segments.shape[0]
            if k:
                cols = w.segment_columns
                for j in range(5):
                    seg[j, i, :k] = cols[j]
                seg[5, i, :k], seg[6, i, :k] = w.segments[:, 2], w.segments[:, 3]
                seg_own[i, :k], seg_ok[i, :k] = w.segment_owner, True
            k = w.circles.shape[0]
            if k:
                cir[:, i, :k] = w.circles.T
                circ_own[i, :k], circ_ok[i, :k] = w.circle_owner, True
        return _Padded(
            seg[0], seg[1], seg[2], seg[3], seg[4], seg[5], seg[6], seg_own, seg_ok, cir[0], cir[1], cir[2], circ_own, circ_ok
        )

    def rows(self, idx: NDArray[np.int64]) -> _Padded:
        """The padded worlds of episodes ``idx``."""
        return _Padded(*(getattr(self, f)[idx] for f in self.__dataclass_fields__))


def _ray_cast(p: _Padded, ox: Array, oy: Array, ux: Array, uy: Array) -> tuple[Array, Array]:
    """World.ray_cast for rays [E, K] against each episode's world: (distance, |cos| incidence)."""
    ox, oy, ux, uy = ox[..., None], oy[..., None], ux[..., None], uy[..., None]
    with np.errstate(divide="ignore", invalid="ignore"):
        ax, ay, ex, ey = p.ax[:, None], p.ay[:, None], p.ex[:, None], p.ey[:, None]
        denom = ux * ey - uy * ex
        wx, wy = ax - ox, ay - oy
        t = (wx * ey - wy * ex) / denom
        s = (wx * uy - wy * ux) / denom
        t[~((t >= 0.0) & (s >= 0.0) & (s <= 1.0) & p.seg_ok[:, None])] = np.inf
        j = np.argmin(t, axis=2)[..., None]
        best = np.take_along_axis(t, j, 2)[..., 0]
        inv = np.take_along_axis(np.broadcast_to(p.inv_len[:, None], t.shape), j, 2)[..., 0]
        cos_inc = np.where(np.isfinite(best), np.abs(np.take_along_axis(denom, j, 2)[..., 0]) * inv, 1.0)
        cx, cy, r = p.cx[:, None], p.cy[:, None], p.r[:, None]
        qx, qy = ox - cx, oy - cy
        b = ux * qx + uy * qy
        cc = qx * qx + qy * qy - r * r
        t = -b - np.sqrt(b * b - cc)
        t[cc <= 0.0] = 0.0
        t[~((t >= 0.0) & p.circ_ok[:, None])] = np.inf
        j = np.argmin(t, axis=2)[..., None]
        tj = np.take_along_axis(t, j, 2)[..., 0]
        hit = tj < best
        nx = np.take_along_axis(np.broadcast_to(qx, t.shape), j, 2)[..., 0] + tj * ux[..., 0]
        ny = np.take_along_axis(np.broadcast_to(qy, t.shape), j, 2)[..., 0] + tj * uy[..., 0]
        rj = np.take_along_axis(np.broadcast_to(r, t.shape), j, 2)[..., 0]
        c = np.where(tj > 0.0, np.abs(ux[..., 0] * nx + uy[..., 0] * ny) / rj, 1.0)
        best = np.where(hit, tj, best)
        cos_inc = np.where(hit, c, cos_inc)
    return best, np.minimum(cos_inc, 1.0)


def _lost(d: Array, cos_inc: Array | float, model: SonarModel, rmax: float) -> Array:
    return np.where((cos_inc < math.cos(model.critical_angle_rad)) | (d < model.min_range_m) | (d > rmax), np.inf, d)


def _scan(p: _Padded, poses: Array, params_mounts: tuple[Array, Array, Array, Array], model: SonarModel, rmax: float) -> Array:
    """sonar.scan's deterministic part for poses [E, 3]: the nearest kept echo [E, N] (inf for none)."""
    bx, by, bc, bs = params_mounts
    c = np.array([math.cos(t) for t in poses[:, 2]])[:, None]
    s = np.array([math.sin(t) for t in poses[:, 2]])[:, None]
    X, Y = poses[:, 0:1], poses[:, 1:2]
    ox, oy = X + c * bx - s * by, Y + s * bx + c * by
    ux, uy = c * bc - s * bs, s * bc + c * bs
    if model.aperture_rad <= 0.0:
        dist, ci = _ray_cast(p, ox, oy, ux, uy)
        return _lost(dist, ci, model, rmax)
    half = model.aperture_rad / 2
    cos_a, sin_a = math.cos(half), math.sin(half)
    o3x, o3y, u3x, u3y = ox[..., None], oy[..., None], ux[..., None], uy[..., None]
    best = np.full(ox.shape, np.inf)

    def candidates(px: Array, py: Array, ok_rows: Mask, minus: Array | None = None) -> Array:
        dx, dy = px - o3x, py - o3y
        n = np.hypot(dx, dy)
        ok = ((dx * u3x + dy * u3y) >= n * cos_a) & ok_rows
        d = np.where(ok, np.maximum(n - minus, 0.0) if minus is not None else n, np.inf)
        return np.min(_lost(d, 1.0, model, rmax), axis=2)

    with np.errstate(divide="ignore", invalid="ignore"):
        best = np.minimum(best, candidates(p.cx[:, None], p.cy[:, None], p.circ_ok[:, None], p.r[:, None]))
        ax, ay, ex, ey, il = p.ax[:, None], p.ay[:, None], p.ex[:, None], p.ey[:, None], p.inv_len[:, None]
        t = np.clip(((o3x - ax) * ex + (o3y - ay) * ey) * (il * il), 0.0, 1.0)
        for px, py in ((ax + t * ex, ay + t * ey), (ax, ay), (p.bx[:, None], p.by[:, None])):
            best = np.minimum(best, candidates(px, py, p.seg_ok[:, None]))
    for vx, vy in ((ux * cos_a + uy * sin_a, uy * cos_a - ux * sin_a), (ux * cos_a - uy * sin_a, uy * cos_a + ux * sin_a)):
        dist, ci = _ray_cast(p, ox, oy, vx, vy)
        best = np.minimum(best, _lost(dist, ci, model, rmax))
    return best


def _box_distance(fp: Footprint, bx: Array, by: Array) -> Array:
    return np.hypot(np.maximum(np.abs(bx) - fp.half_length_m, 0.0), np.maximum(np.abs(by) - fp.half_width_m, 0.0))


_SIGNS = np.array([[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]])


def _clearance(p: _Padded, fp: Footprint, poses: Array) -> Array:
    """collision.clearance (solid=False) of the footprint at poses [E, 3]: distances [E]."""
    x, y = poses[:, 0:1], poses[:, 1:2]
    c = np.array([math.cos(t) for t in poses[:, 2]])[:, None]
    s = np.array([math.sin(t) for t in poses[:, 2]])[:, None]
    best = np.full(poses.shape[0], np.inf)
    with np.errstate(divide="ignore", invalid="ignore"):
        dx, dy = p.ax - x, p.ay - y
        ax, ay = c * dx + s * dy - fp.offset_x_m, c * dy - s * dx
        ex, ey = c * p.ex + s * p.ey, c * p.ey - s * p.ex
        hx, hy = fp.half_length_m, fp.half_width_m
        cx, cy = (_SIGNS[:, 0] * hx)[:, None, None], (_SIGNS[:, 1] * hy)[:, None, None]
        sp = np.clip(((cx - ax) * ex + (cy - ay) * ey) / (ex * ex + ey * ey), 0.0, 1.0)
        corner = np.min(np.hypot(cx - ax - sp * ex, cy - ay - sp * ey), axis=0)
        d = np.minimum(np.minimum(_box_distance(fp, ax, ay), _box_distance(fp, ax + ex, ay + ey)), corner)
        ix, iy = 1.0 / ex, 1.0 / ey
        tx1, tx2 = (-hx - ax) * ix, (hx - ax) * ix
        ty1, ty2 = (-hy - ay) * iy, (hy - ay) * iy
        enter = np.maximum(np.maximum(np.minimum(tx1, tx2), np.minimum(ty1, ty2)), 0.0)
        leave = np.minimum(np.minimum(np.maximum(tx1, tx2), np.maximum(ty1, ty2)), 1.0)
        d[enter <= leave] = 0.0
        d[~p.seg_ok] = np.inf
        j = np.argmin(d, axis=1)
        best = np.where(p.seg_ok.any(axis=1), d[np.arange(len(j)), j], best)
        dx, dy = p.cx - x, p.cy - y
        qx, qy = c * dx + s * dy - fp.offset_x_m, c * dy - s * dx
        d = np.maximum(_box_distance(fp, qx, qy) - p.r, 0.0)
        d[~p.circ_ok] = np.inf
        dj = d[np.arange(len(d)), np.argmin(d, axis=1)]
    return np.where(dj < best, dj, best)


def run_batch(
    controller: Controller,
    worlds: Sequence[World],
    starts: Sequence[Pose],
    goals: Sequence[Sequence[float]],
    sonar: SonarModel,
    *,
    seeds: Sequence[int] | None = None,
    limits: Limits | None = None,
) -> BatchResult:
    """``nav_impl.fast.loop.run_batch`` in numpy: the same rows, without numba."""
    limits = limits or Limits()
    params = controller.params
    dt, rmax, n = params.period_s, params.range_max_m, len(params.sensors)
    e = len(worlds)
    if not (len(starts) == len(goals) == e) or (seeds is not None and len(seeds) != e):
        raise InputError(f"tasks={e!r}: worlds, starts, goals and seeds must have one entry per episode")
    fp = Footprint.of(params)
    pad = _Padded.of(worlds)
    mounts = _mounts(params)
    pose = np.array([[float(s[0]), float(s[1]), float(s[2])] for s in starts]).reshape(e, 3)
    goal = [(float(g[0]), float(g[1])) for g in goals]
    c = np.empty(e)
    for i in range(e):
        c[i], owner = clearance(worlds[i], fp, (pose[i, 0], pose[i, 1], pose[i, 2]))
        if c[i] <= limits.contact_tol_m:
            raise InputError(f"starts[{i}]={pose[i].tolist()!r}: the footprint touches obstacle {owner}")
    rngs = [np.random.default_rng(s) for s in (seeds or [0] * e)] if sonar.random else []
    monitors = [DeadlockMonitor(limits, dt, float(np.hypot(goal[i][0] - pose[i, 0], goal[i][1] - pose[i, 1]))) for i in range(e)]
    outcome = np.full(e, 3)
    t_end, min_c, n_ticks = np.zeros(e), c.copy(), np.zeros(e, dtype=np.int64)
    hit_t, hit_o = np.full(e, np.nan), np.full(e, -1, dtype=np.int64)
    active = np.ones(e, dtype=bool)
    memory = [controller.initial_memory] * e
    last = ticks(limits.time_limit_s, dt)
    for k in range(last + 1):
        t = k * dt
        idx = np.flatnonzero(active)
        if not idx.size:
            break
        rho = np.array([float(np.hypot(goal[i][0] - pose[i, 0], goal[i][1] - pose[i, 1])) for i in idx])
        done = rho <= params.goal_tol_m
        outcome[idx[done]], t_end[idx[done]], active[idx[done]] = 0, t, False
        if k == last:
            t_end[idx[~done]], active[idx] = t, False
            break
        idx, rho = idx[~done], rho[~done]
        if not idx.size:
            break
        d = _scan(pad.rows(idx), pose[idx], mounts, sonar, rmax)
        echo = np.isfinite(d)
        d[~echo] = rmax
        if sonar.random:
            for row, i in enumerate(idx.tolist()):
                g = rngs[i]
                noise = g.normal(0.0, 1.0, n) * sonar.noise_std_m
                r = np.clip(np.where(echo[row], d[row] + noise, d[row]), 0.0, rmax)
                r = np.where(g.random(n) < sonar.dropout_prob, rmax, r)
                d[row] = np.where(g.random(n) < sonar.invalid_prob, np.nan, r)
        cmd = np.empty((idx.size, 2))
        nxt = np.empty((idx.size, 3))
        for row, i in enumerate(idx.tolist()):
            p0 = (pose[i, 0], pose[i, 1], pose[i, 2])
            _, xi = goal_polar_scalar(p0, goal[i])
            r = controller.program.run(d[row].tolist(), float(rho[row]), xi, memory[i])
            memory[i] = r.memory
            cmd[row] = r.v_mps, r.omega_radps
            nxt[row] = arc_pose(p0, r.v_mps, r.omega_radps, dt)
        c_next = _clearance(pad.rows(idx), fp, nxt)
        n_ticks[idx] = k + 1
        for row, i in enumerate(idx.tolist()):
            v, w = float(cmd[row, 0]), float(cmd[row, 1])
            lip = point_speed_bound(v, w, fp.reach_m)
            p0 = (pose[i, 0], pose[i, 1], pose[i, 2])
            if not (c[i] > limits.contact_tol_m and (c[i] + c_next[row] - lip * dt) / 2.0 > limits.contact_tol_m):
                hit = first_contact(worlds[i], fp, p0, v, w, dt, float(c[i]), float(c_next[row]), limits.contact_tol_m)
                if hit is not None:
                    outcome[i], t_end[i], hit_t[i], hit_o[i] = 1, t + hit.time_s, t + hit.time_s, hit.obstacle
                    pose[i], min_c[i], active[i] = hit.pose, min(float(min_c[i]), 0.0), False
                    continue
            pose[i], c[i] = nxt[row], c_next[row]
            min_c[i] = min(float(min_c[i]), float(c_next[row]))
            why = monitors[i].update(k, float(rho[row]), v, w)
            if why is not None:
                outcome[i], t_end[i], active[i] = 2, (k + 1) * dt, False
    return BatchResult(
        outcome=tuple(OUTCOMES[o] for o in outcome),
        time_s=t_end,
        final_pose=np.stack([pose[:, 0], pose[:, 1], np.array([wrap(float(a)) for a in pose[:, 2]])], axis=1),
        min_clearance_m=min_c,
        ticks=n_ticks,
        stagnation_s=np.array([m.stagnation_s for m in monitors]),
        contact_time_s=hit_t,
        contact_obstacle=hit_o,
    )
