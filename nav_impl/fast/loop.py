"""The compiled closed loop's Python face: pack a task, run the numba kernels, unpack an Episode.

``run_episode`` has ``nav_impl.sim.episode.run_episode``'s signature and returns the same
``Episode`` (same outcome, reason, times, poses, readings, commands, states, digest);
``run_batch`` runs many episodes in one compiled call and returns their key numbers only.
"""

from __future__ import annotations

import math
import threading
import time
from collections.abc import Sequence
from dataclasses import dataclass
from functools import lru_cache
from types import ModuleType
from typing import Any

import numpy as np
from numpy.typing import NDArray

from nav_impl.controller import Controller
from nav_impl.fast import jit
from nav_impl.sim.collision import MAX_EVALUATIONS, Contact, ContactSearchError, Footprint, clearance
from nav_impl.sim.deadlock import Limits, ticks
from nav_impl.sim.episode import OUTCOMES, Episode
from nav_impl.sim.kinematics import Pose, wrap
from nav_impl.sim.sonar import SonarModel
from nav_impl.sim.world import Array, World
from spec.errors import InputError
from spec.params import Params

_ERROR = 4  # the kernels' outcome code for a contact search that could not settle
_TOUCHING = 5  # and for a start whose footprint touches an obstacle


@dataclass(frozen=True)
class PackedWorld:
    """A world as the kernels read it (see ``nav_impl.fast.kernels``)."""

    segs: Array
    seg_own: NDArray[np.int64]
    circ: Array
    circ_own: NDArray[np.int64]
    solid: bool  # whether the world has polygons (the start's clearance then needs the inside test)

    @staticmethod
    def of(world: World) -> PackedWorld:
        """Pack ``world`` (its cached arrays, in the reference's row order); the last worlds packed
        are remembered by identity (hashing a world costs more than a short episode)."""
        hit = _PACKED.get(id(world))
        if hit is not None and hit[0] is world:
            return hit[1]
        packed = PackedWorld._pack(world)
        if len(_PACKED) >= 256:
            del _PACKED[next(iter(_PACKED))]
        _PACKED[id(world)] = (world, packed)
        return packed

    @staticmethod
    def _pack(world: World) -> PackedWorld:
        ax, ay, ex, ey, inv = world.segment_columns
        seg = world.segments
        segs = np.ascontiguousarray(np.stack([ax, ay, ex, ey, inv, seg[:, 2], seg[:, 3]], axis=1).reshape(-1, 7))
        circ = np.ascontiguousarray(world.circles)
        return PackedWorld(segs, world.segment_owner.copy(), circ, world.circle_owner.copy(), bool(world.polygon_edges.any()))

    def arrays(self) -> tuple[Array, NDArray[np.int64], Array, NDArray[np.int64]]:
        """The tuple the kernels take."""
        return (self.segs, self.seg_own, self.circ, self.circ_own)


_PACKED: dict[int, tuple[World, PackedWorld]] = {}


@lru_cache(maxsize=64)
def sonar_row(model: SonarModel) -> Array:
    """The kernels' sonar row: half aperture, its cos and sin, cos critical angle, min range,
    noise std, dropout and invalid probabilities, random flag."""
    half = model.aperture_rad / 2
    return np.array(
        [
            half,
            math.cos(half),
            math.sin(half),
            math.cos(model.critical_angle_rad),
            model.min_range_m,
            model.noise_std_m,
            model.dropout_prob,
            model.invalid_prob,
            1.0 if model.random else 0.0,
        ]
    )


@lru_cache(maxsize=32)
def _mount(params: Params) -> Array:
    """Mount rows (x, y, cos delta, sin delta), with the reference's numpy cos and sin."""
    s = params.sensors.sonars
    a = np.array([p.delta_rad for p in s])
    return np.ascontiguousarray(
        np.stack([np.array([p.x_m for p in s]), np.array([p.y_m for p in s]), np.cos(a), np.sin(a)], axis=1)
    )


def _cfg(params: Params, limits: Limits) -> Array:
    fp = Footprint.of(params)
    return np.array(
        [
            params.range_max_m,
            params.goal_tol_m,
            params.period_s,
            fp.offset_x_m,
            fp.half_length_m,
            fp.half_width_m,
            fp.reach_m,
            limits.contact_tol_m,
        ]
    )


def _lim(params: Params, limits: Limits) -> Array:
    dt = params.period_s
    return np.array(
        [
            ticks(limits.time_limit_s, dt),
            ticks(limits.stall_s, dt) if limits.stall_s > 0 else 0,
            limits.still_v_mps,
            limits.still_omega_radps,
            ticks(limits.progress_window_s, dt),
            limits.progress_m,
            MAX_EVALUATIONS,
        ],
        dtype=float,
    )


@dataclass(frozen=True)
class _Compiled:
    """What one controller's episodes share: the compiled module, mounts, leaf codes, state names,
    and the kernels' ``cfg`` and ``lim`` rows by Limits (built once: Params hash slowly)."""

    mod: ModuleType
    mount: Array
    codes: NDArray[np.int64]
    names: NDArray[np.object_]  # each leaf's state name (an object array: indexing it by the leaves is 4x a map)
    params: Params
    rows: dict[Limits, tuple[Array, Array]]

    def tables(self, limits: Limits) -> tuple[Array, Array]:
        """The ``cfg`` and ``lim`` rows for ``limits``."""
        hit = self.rows.get(limits)
        if hit is None:
            hit = self.rows[limits] = (_cfg(self.params, limits), _lim(self.params, limits))
        return hit


#: The generator handed to the kernels for a sonar model that draws nothing (it is never read).
_IDLE_RNG = np.random.default_rng(0)


class _Generators(threading.local):
    """Typed one-element lists of generators for ``episode_of`` (a list is cheap to pass, a bare
    Generator is not, and building a list costs more than reseeding the one it holds), per thread."""

    idle: Any = None
    seeded: Any = None
    held: np.random.Generator | None = None

    def of(self, sonar: SonarModel, seed: int) -> Any:
        """The list for an episode: the idle generator, or this thread's generator reseeded to ``seed``."""
        if not sonar.random:
            if self.idle is None:
                self.idle = _typed_list(_IDLE_RNG)
            return self.idle
        if self.seeded is None:
            self.held = np.random.default_rng(seed)
            self.seeded = _typed_list(self.held)
        else:
            assert self.held is not None
            self.held.bit_generator.state = np.random.default_rng(seed).bit_generator.state
        return self.seeded


_GENERATORS = _Generators()


def _typed_list(rng: np.random.Generator) -> Any:
    from numba.typed import List  # numba.typed resolves its names lazily, through an import per access

    return List([rng])


_BY_CONTROLLER: dict[int, tuple[Controller, _Compiled]] = {}


def _compiled(controller: Controller) -> _Compiled:
    """The controller's compiled loop, remembered by identity (hashing Params per episode is slow)."""
    hit = _BY_CONTROLLER.get(id(controller))
    if hit is not None and hit[0] is controller:
        return hit[1]
    c = _Compiled(
        _module(controller),
        _mount(controller.params),
        controller.tree.leaf_codes.astype(np.int64),
        np.array([s.value for s in controller.tree.leaf_states], dtype=object),
        controller.params,
        {},
    )
    if len(_BY_CONTROLLER) >= 64:
        del _BY_CONTROLLER[next(iter(_BY_CONTROLLER))]
    _BY_CONTROLLER[id(controller)] = (controller, c)
    return c


def _module(controller: Controller) -> ModuleType:
    """The compiled module of the controller's pipeline; its first call per process is warmed and timed."""
    t0 = time.perf_counter()
    mod = jit.module(controller.program)
    if mod.__name__ not in jit.COMPILE_S:
        _warm(mod, controller)
        jit.timed_first_call(mod.__name__, t0)
    return mod


def _warm(mod: ModuleType, controller: Controller) -> None:
    """Compile (or load from the cache) both entry points, so the first example pays nothing."""
    params = controller.params
    lim = Limits(time_limit_s=params.period_s * 2)
    w = PackedWorld.of(World())
    codes = controller.tree.leaf_codes.astype(np.int64)
    rec = _records(ticks(lim.time_limit_s, params.period_s), len(params.sensors))
    args = (w.arrays(), _mount(params), sonar_row(SonarModel()), _cfg(params, lim), _lim(params, lim), codes)
    mod.episode_of(0.0, 0.0, 0.0, math.inf, 1.0, 0.0, *args, _GENERATORS.of(SonarModel(), 0), *rec, True)


def _records(last: int, n: int) -> tuple[Array, Array, Array, NDArray[np.int64], Array]:
    return (
        np.empty((last + 2, 3)),
        np.empty(last + 2),
        np.empty((last + 1, 2)),
        np.empty(last + 1, dtype=np.int64),
        np.empty((last + 1, n)),
    )


def _start(mod: ModuleType, world: World, params: Params, start: Sequence[float]) -> tuple[Pose, float]:
    """The start pose and its clearance (``collision.clearance`` with solid=True: the kernel's
    clearance, then the reference's inside-a-polygon test); NaN, which the kernel computes itself,
    for a world without polygons."""
    pose = (float(start[0]), float(start[1]), float(start[2]))
    if not PackedWorld.of(world).solid:
        return pose, math.nan
    fp = Footprint.of(params)
    c = float(mod.clearance(*pose, *PackedWorld.of(world).arrays(), fp.offset_x_m, fp.half_length_m, fp.half_width_m)[0])
    if c > 0.0 and world.polygon_edges.any():
        x, y, th = pose
        if world.polygon_at(x + fp.offset_x_m * math.cos(th), y + fp.offset_x_m * math.sin(th)) >= 0:
            return pose, 0.0
    return pose, c


def run_episode(
    controller: Controller,
    world: World,
    start: Pose,
    goal_xy: Sequence[float],
    sonar: SonarModel,
    *,
    seed: int = 0,
    limits: Limits | None = None,
) -> Episode:
    """``nav_impl.sim.episode.run_episode`` through the compiled loop: the same Episode, bit for bit."""
    limits = limits or Limits()
    params = controller.params
    dt = params.period_s
    comp = _compiled(controller)
    mod = comp.mod
    gx, gy = float(goal_xy[0]), float(goal_xy[1])
    pose, c0 = _start(mod, world, params, start)
    if c0 <= limits.contact_tol_m:
        _touching(world, params, pose)
    last = ticks(limits.time_limit_s, dt)
    poses, clear, cmds, leaves, reads = _records(last, len(params.sensors))
    args = (PackedWorld.of(world).arrays(), comp.mount, sonar_row(sonar), *comp.tables(limits))
    rngs = _GENERATORS.of(sonar, seed)
    r = mod.episode_of(*pose, c0, gx, gy, *args, comp.codes, rngs, poses, clear, cmds, leaves, reads, True)
    outcome, n = int(r[0]), int(r[1])
    if outcome == _ERROR:
        _raise(r, pose)
    if outcome == _TOUCHING:
        _touching(world, params, pose)
    states: tuple[str, ...] = tuple(comp.names[leaves[:n]].tolist())
    rows = n + 1
    times: Array = np.arange(rows, dtype=np.float64) * dt  # k * dt, as the reference computes each
    contact = None
    if outcome == 1:
        contact = Contact(float(r[10]), (float(r[11]), float(r[12]), float(r[13])), int(r[14]))
        times[-1] = contact.time_s
    final = (float(r[3]), float(r[4]), float(r[5]))
    return Episode(
        outcome=OUTCOMES[outcome],
        reason=_reason(outcome, r, states, limits, params),
        time_s=float(r[2]),
        final_pose=(final[0], final[1], wrap(final[2])),
        min_clearance_m=float(r[6]),
        contact=contact,
        stagnation_s=float(r[15]),
        times_s=times,
        poses=poses[:rows].copy(),
        clearance_m=clear[:rows].copy(),
        commands=cmds[:n].copy(),
        states=states,
        readings=reads[:n].copy(),
    )


def _touching(world: World, params: Params, pose: Pose) -> None:
    raise InputError(f"start={list(pose)!r}: the footprint touches obstacle {clearance(world, Footprint.of(params), pose)[1]}")


def _raise(r: Any, pose: Pose) -> None:
    if int(r[9]) == 2:
        raise ContactSearchError(f"pose={list(pose)!r}: clearance is NaN (a degenerate obstacle reached the simulator)")
    raise ContactSearchError(
        f"the contact search over one period did not settle within {MAX_EVALUATIONS} clearance evaluations"
        f" (clearance {float(r[11])!r} at t={float(r[10])!r})"
    )


def _reason(outcome: int, r: Any, states: tuple[str, ...], limits: Limits, params: Params) -> str:
    """episode.run_episode's reason text, from the kernel's summary."""
    if outcome == 0:
        return f"rho={float(r[10]):.4f} m <= goal_tol_m={params.goal_tol_m:g}"
    if outcome == 1:
        return f"footprint touches obstacle {int(r[14])} at t={float(r[10]):.4f} s in state {states[-1]}"
    if outcome == 2:
        if int(r[9]) == 1:
            return f"stall: still for {limits.stall_s:g} s in state {states[-1]}"
        return f"no progress: best rho {float(r[8]):.3f} m improved < {limits.progress_m:g} m in {limits.progress_window_s:g} s"
    return f"no outcome within {limits.time_limit_s:g} s"


@dataclass(frozen=True)
class BatchResult:
    """Key numbers of many episodes (row e is task e): outcome names, end time, final pose
    (theta wrapped), minimum clearance, ticks run, stagnation, and the contact of each collision
    (time, obstacle; NaN and -1 otherwise). Replay one task with ``run_episode`` for its record."""

    outcome: tuple[str, ...]
    time_s: Array
    final_pose: Array
    min_clearance_m: Array
    ticks: NDArray[np.int64]
    stagnation_s: Array
    contact_time_s: Array
    contact_obstacle: NDArray[np.int64]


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
    """Run episode e (``worlds[e]`` from ``starts[e]`` to ``goals[e]``, ``seeds[e]``) for every e in
    one compiled call; each row equals ``run_episode``'s key numbers for that task."""
    limits = limits or Limits()
    params = controller.params
    comp = _compiled(controller)
    mod = comp.mod
    e = len(worlds)
    if not (len(starts) == len(goals) == e) or (seeds is not None and len(seeds) != e):
        raise InputError(f"tasks={e!r}: worlds, starts, goals and seeds must have one entry per episode")
    seeds = list(seeds) if seeds is not None else [0] * e
    packed = [PackedWorld.of(w) for w in worlds]
    x0 = np.empty((e, 3))
    c0 = np.empty(e)
    for i, (w, s) in enumerate(zip(worlds, starts)):
        pose, c = _start(mod, w, params, s)
        if c <= limits.contact_tol_m:
            raise InputError(f"starts[{i}]={list(pose)!r}: the footprint touches an obstacle")
        x0[i], c0[i] = pose, c
    seg_off = np.concatenate([[0], np.cumsum([p.segs.shape[0] for p in packed])]).astype(np.int64)
    circ_off = np.concatenate([[0], np.cumsum([p.circ.shape[0] for p in packed])]).astype(np.int64)
    segs = np.ascontiguousarray(np.concatenate([p.segs for p in packed]).reshape(-1, 7))
    circ = np.ascontiguousarray(np.concatenate([p.circ for p in packed]).reshape(-1, 3))
    seg_own = np.concatenate([p.seg_own for p in packed]).astype(np.int64)
    circ_own = np.concatenate([p.circ_own for p in packed]).astype(np.int64)
    from numba.typed import List

    rngs = List([np.random.default_rng(s) if sonar.random else _IDLE_RNG for s in seeds])
    out = np.empty((e, 16))
    codes = comp.codes
    g = np.ascontiguousarray(np.array([[float(a), float(b)] for a, b in goals]).reshape(e, 2))
    cfg, lim = comp.tables(limits)
    mod.batch(
        x0, c0, g, segs, seg_own, seg_off, circ, circ_own, circ_off, comp.mount, sonar_row(sonar), cfg, lim, codes, rngs, out
    )
    touching = np.flatnonzero(out[:, 0] == _TOUCHING)
    if touching.size:
        i = int(touching[0])
        raise InputError(f"starts[{i}]={list(map(float, x0[i]))!r}: the footprint touches an obstacle")
    bad = np.flatnonzero(out[:, 0] == _ERROR)
    if bad.size:
        _raise(out[int(bad[0])], tuple(x0[int(bad[0])]))
    outcome = out[:, 0].astype(int)
    wrapped = np.array([wrap(float(t)) for t in out[:, 5]])
    hit = outcome == 1
    return BatchResult(
        outcome=tuple(OUTCOMES[o] for o in outcome),
        time_s=out[:, 2].copy(),
        final_pose=np.stack([out[:, 3], out[:, 4], wrapped], axis=1),
        min_clearance_m=out[:, 6].copy(),
        ticks=out[:, 1].astype(np.int64),
        stagnation_s=out[:, 15].copy(),
        contact_time_s=np.where(hit, out[:, 10], np.nan),
        contact_obstacle=np.where(hit, out[:, 14], -1).astype(np.int64),
    )
