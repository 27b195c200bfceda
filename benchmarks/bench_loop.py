"""Closed-loop step cost, side by side in one process: IR-SIM, navproof's reference step, the
compiled single robot, the compiled batch and two bare ray-cast kernels, on the same world: the
exact cast of every ray against every obstacle, and the loop's own cast (the sector index, rebuilt
as the robot moves) along the single robots' trajectories.

The world: a 10 x 10 m room (4 walls) with 20 poles, 8 beams of 4 m, dt 0.1 s. Each round times
every contender once, in turn (interleaved, so machine load hits all alike); the script prints each
one's median time per robot-step over the rounds and the ratios. A robot standing still (Pause)
reuses its scan and decision, so the single robot is also timed on the same episodes ended at a
1 s stall (``moving``): nearly every step a moving one. Not a test: nothing is asserted.
Run after ``pip install -e ".[bench]"``: python benchmarks/bench_loop.py [--rounds 7] [--batch 256]
[--baseline REV] (``--baseline main`` also times main's compiled single robot in a process of its
own, in the same rounds, and prints the ratio).
"""

from __future__ import annotations

import argparse
import contextlib
import io
import math
import os
import platform
import statistics
import subprocess
import sys
import tarfile
import tempfile
import time
from collections.abc import Callable
from dataclasses import replace
from io import BytesIO
from pathlib import Path

import numpy as np

from nav_impl.controller import Controller
from nav_impl.fast import jit, loop
from nav_impl.sim.deadlock import Limits
from nav_impl.sim.episode import run_episode
from nav_impl.sim.sonar import sonar_model
from nav_impl.sim.world import Circle, Segment, World
from spec.configs import CONFIGS

ROOM_M = 10.0
RADIUS_M = 0.15
RANGE_M = 4.0
LIMITS = Limits(time_limit_s=40.0, stall_s=0.0, progress_window_s=1000.0)
#: The same episodes, ended once the robot has stood still for 1 s: nearly every step a moving one.
MOVING = Limits(time_limit_s=40.0, stall_s=1.0, progress_window_s=1000.0)
ROOT = Path(__file__).resolve().parents[1]


def _poles(seed: int = 0) -> list[tuple[float, float]]:
    """20 pole centres in the room, at least 0.6 m apart and clear of the start corner."""
    rng = np.random.default_rng(seed)
    out: list[tuple[float, float]] = []
    while len(out) < 20:
        x, y = (float(v) for v in rng.uniform(1.0, ROOM_M - 1.0, 2))
        if math.hypot(x - 1.0, y - 1.0) > 1.0 and all(math.hypot(x - a, y - b) > 0.6 for a, b in out):
            out.append((x, y))
    return out


def _world(poles: list[tuple[float, float]]) -> World:
    walls = [(0, 0, ROOM_M, 0), (ROOM_M, 0, ROOM_M, ROOM_M), (ROOM_M, ROOM_M, 0, ROOM_M), (0, ROOM_M, 0, 0)]
    return World((*(Circle(x, y, RADIUS_M) for x, y in poles), *(Segment(*map(float, w)) for w in walls)))


def _starts(world: World, ctl: Controller, n: int) -> list[tuple[float, float, float]]:
    """Start poses spread over the room whose footprint is clear."""
    from nav_impl.sim.collision import Footprint, clearance

    rng = np.random.default_rng(1)
    fp = Footprint.of(ctl.params)
    out: list[tuple[float, float, float]] = []
    while len(out) < n:
        x, y, th = (
            float(rng.uniform(0.6, ROOM_M - 0.6)),
            float(rng.uniform(0.6, ROOM_M - 0.6)),
            float(rng.uniform(-math.pi, math.pi)),
        )
        if clearance(world, fp, (x, y, th))[0] > 0.1:
            out.append((x, y, th))
    return out


def _irsim(poles: list[tuple[float, float]], workdir: str) -> Callable[[int], float] | str:
    """IR-SIM's step on the same world (headless), or why it cannot run."""
    try:
        import irsim
        import yaml
    except ImportError as e:
        return f"IR-SIM not importable ({e}); install the bench extra"
    cfg = {
        "world": {
            "height": ROOM_M,
            "width": ROOM_M,
            "step_time": 0.1,
            "sample_time": 0.1,
            "offset": [0, 0],
            "collision_mode": "unobstructed",
        },
        "robot": [
            {
                "kinematics": {"name": "diff"},
                "shape": {"name": "rectangle", "length": 0.44, "width": 0.38},
                "state": [1.0, 1.0, 0.0],
                "goal": [9.0, 9.0, 0.0],
                "behavior": {"name": "dash"},
                "sensors": [{"name": "lidar2d", "range_min": 0.0, "range_max": RANGE_M, "angle_range": math.pi, "number": 8}],
            }
        ],
        "obstacle": [
            {
                "number": len(poles),
                "distribution": {"name": "manual"},
                "shape": [{"name": "circle", "radius": RADIUS_M}],
                "state": [[x, y, 0.0] for x, y in poles],
            },
            {
                "number": 4,
                "distribution": {"name": "manual"},
                "shape": [
                    {"name": "linestring", "vertices": v}
                    for v in (
                        [[0, 0], [ROOM_M, 0]],
                        [[ROOM_M, 0], [ROOM_M, ROOM_M]],
                        [[ROOM_M, ROOM_M], [0, ROOM_M]],
                        [[0, ROOM_M], [0, 0]],
                    )
                ],
                "state": [[0.0, 0.0, 0.0]] * 4,
            },
        ],
    }
    path = os.path.join(workdir, "bench_world.yaml")
    with open(path, "w") as f:
        yaml.safe_dump(cfg, f)
    with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
        env = irsim.make(path, display=False, headless=True, log_level="ERROR")

    def steps(n: int) -> float:
        t0 = time.perf_counter()
        for k in range(n):
            if k % 60 == 0:
                env.reset()  # keep the robot driving (dash reaches the goal in about 12 s)
            env.step()
        return (time.perf_counter() - t0) / n

    return steps


def _single(
    ctl: Controller, world: World, starts: list[tuple[float, float, float]], limits: Limits = LIMITS
) -> Callable[[], float]:
    """The compiled single robot's timer: 16 recorded episodes through ``loop.run_episode``."""
    sonar, goal = sonar_model("ray"), (9.0, 9.0)

    def single() -> float:
        t0, ticks = time.perf_counter(), 0
        for s in starts[:16]:
            ticks += loop.run_episode(ctl, world, s, goal, sonar, limits=limits).ticks
        return (time.perf_counter() - t0) / ticks

    return single


def _serve() -> None:
    """The baseline's side (run in its tree): time the compiled single robot once per input line."""
    ctl, world = _controller(), _world(_poles())
    single = _single(ctl, world, _starts(world, ctl, 16))
    single()
    for _ in sys.stdin:
        print(single(), flush=True)


def _baseline(rev: str, into: Path) -> Callable[[], float]:
    """The compiled single robot of revision ``rev`` (``git archive`` into ``into``), timed in a
    process of its own that serves one measurement per request."""
    data = subprocess.run(["git", "archive", "--format=tar", rev], cwd=ROOT, capture_output=True, check=True).stdout
    with tarfile.open(fileobj=BytesIO(data)) as tar:
        tar.extractall(into, filter="data")
    env = {**os.environ, "PYTHONPATH": str(into)}
    cmd = [sys.executable, str(Path(__file__).resolve()), "--serve"]
    proc = subprocess.Popen(cmd, cwd=into, env=env, stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
    assert proc.stdin is not None and proc.stdout is not None
    stdin, stdout = proc.stdin, proc.stdout

    def single() -> float:
        stdin.write("\n")
        stdin.flush()
        return float(stdout.readline())

    return single


def _controller() -> Controller:
    cfg = CONFIGS["corrected"]
    return Controller(cfg.variant, replace(cfg.params, range_max_m=RANGE_M), cfg.law, cfg.policy)


def main() -> None:
    """Measure in interleaved rounds and print medians and ratios."""
    ap = argparse.ArgumentParser()
    ap.add_argument("--rounds", type=int, default=7)
    ap.add_argument("--batch", type=int, default=256)
    ap.add_argument("--irsim-steps", type=int, default=120)
    ap.add_argument("--baseline", help="also time this git revision's compiled single robot, interleaved (e.g. main)")
    ap.add_argument("--serve", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.serve:
        _serve()
        return
    ctl = _controller()
    params = ctl.params
    poles = _poles()
    world = _world(poles)
    sonar = sonar_model("ray")
    goal = (9.0, 9.0)
    starts = _starts(world, ctl, args.batch)
    cpu = platform.processor() or platform.machine()
    print(f"machine: {cpu}, {os.cpu_count()} cores, load {os.getloadavg()[0]:.1f}, numba {jit.AVAILABLE}")
    print(f"tree measured: {Path(loop.__file__).parents[2]}")
    room = f"{ROOM_M:g} x {ROOM_M:g} m room"
    print(f"world: {len(poles)} poles of {RADIUS_M} m and 4 walls in a {room}, 8 beams of {RANGE_M:g} m, dt {params.period_s} s")
    if not jit.AVAILABLE:
        raise SystemExit("numba is not installed: the compiled contenders cannot run (pip install -e '.[bench]')")

    t0 = time.perf_counter()
    mod = loop._module(ctl)
    print(f"compile (or cache load) of the loop: {time.perf_counter() - t0:.2f} s, first call")
    loop.run_batch(ctl, [world], starts[:1], [goal], sonar, limits=LIMITS)  # the batch entry's first call
    pw = loop.PackedWorld.of(world)
    mount = loop._mount(params)
    rays_poses = np.array(starts)
    rays_out = np.empty((len(starts), 8))
    mod.ray_kernel(rays_poses, pw.segs, pw.circ, mount, rays_out)
    episodes = [loop.run_episode(ctl, world, s, goal, sonar, limits=LIMITS) for s in starts[:16]]
    track = np.concatenate([e.poses for e in episodes])
    held = sum(int(np.all(e.poses[1:] == e.poses[:-1], axis=1).sum()) for e in episodes) / sum(e.ticks for e in episodes)
    moving = [loop.run_episode(ctl, world, s, goal, sonar, limits=MOVING) for s in starts[:16]]
    held_moving = sum(int(np.all(e.poses[1:] == e.poses[:-1], axis=1).sum()) for e in moving) / sum(e.ticks for e in moving)
    print(f"single robot's steps standing still (pose held, as in Pause): {held:.0%}; {held_moving:.0%} ending at a 1 s stall")
    track_out = np.empty((len(track), 8))
    ring = float(np.hypot(mount[:, 0], mount[:, 1]).max())
    n_obs = pw.segs.shape[0] + pw.circ.shape[0]

    def track_cast() -> None:
        centre, tab, cnt = np.full(2, np.nan), np.empty((128, n_obs), dtype=np.int64), np.zeros(128, dtype=np.int64)
        mod.ray_track(track, pw.segs, pw.circ, mount, RANGE_M, ring, track_out, centre, tab, cnt)

    track_cast()

    def reference() -> float:
        t0, ticks = time.perf_counter(), 0
        for s in starts[:2]:
            ticks += run_episode(ctl, world, s, goal, sonar, limits=Limits(time_limit_s=6.0, stall_s=0.0)).ticks
        return (time.perf_counter() - t0) / ticks

    single = _single(ctl, world, starts)

    def batch() -> float:
        t0 = time.perf_counter()
        r = loop.run_batch(ctl, [world] * len(starts), starts, [goal] * len(starts), sonar, limits=LIMITS)
        return (time.perf_counter() - t0) / int(r.ticks.sum())

    def rays() -> float:
        reps = 50
        t0 = time.perf_counter()
        for _ in range(reps):
            mod.ray_kernel(rays_poses, pw.segs, pw.circ, mount, rays_out)
        return (time.perf_counter() - t0) / (reps * len(starts))

    def indexed_rays() -> float:
        reps = 5
        t0 = time.perf_counter()
        for _ in range(reps):
            track_cast()
        return (time.perf_counter() - t0) / (reps * len(track))

    with tempfile.TemporaryDirectory() as tmp:
        ir = _irsim(poles, tmp)
        contenders: dict[str, Callable[[], float]] = {}
        if callable(ir):
            contenders["IR-SIM step"] = lambda: ir(args.irsim_steps)
        else:
            print(f"IR-SIM: {ir}")
        contenders |= {
            "navproof reference step": reference,
            "compiled single robot": single,
            "compiled single robot, moving": _single(ctl, world, starts, MOVING),
            "compiled batch (per robot)": batch,
            "bare ray-cast kernel (8 rays)": rays,
            "indexed ray cast (8 rays, loop's)": indexed_rays,
        }
        base = f"compiled single robot ({args.baseline})"
        if args.baseline:
            contenders[base] = _baseline(args.baseline, Path(tmp) / "baseline")
        times: dict[str, list[float]] = {k: [] for k in contenders}
        for _ in range(args.rounds):
            for name, f in contenders.items():
                times[name].append(f())
    med = {k: statistics.median(v) for k, v in times.items()}
    print(f"\nmedian over {args.rounds} interleaved rounds, time per robot-step:")
    for k, v in med.items():
        print(f"  {k:34s} {v * 1e6:10.3f} us   ({1 / v:12,.0f} steps/s)")
    print()
    if "IR-SIM step" in med:
        ir_s = med["IR-SIM step"]
        print(f"IR-SIM ratio: navproof reference {ir_s / med['navproof reference step']:.1f}x")
        print(f"IR-SIM ratio: compiled batch (per robot) {ir_s / med['compiled batch (per robot)']:.0f}x")
        print(f"IR-SIM ratio: compiled single robot {ir_s / med['compiled single robot']:.0f}x")
        moving_s = med["compiled single robot, moving"]
        print(f"IR-SIM ratio: compiled single robot, moving (episodes end at a 1 s stall) {ir_s / moving_s:.0f}x")
    print(f"reference / compiled single robot: {med['navproof reference step'] / med['compiled single robot']:.0f}x")
    if args.baseline:
        print(f"{args.baseline} / this tree, compiled single robot: {med[base] / med['compiled single robot']:.2f}x")
    per_robot = med["compiled batch (per robot)"] / med["bare ray-cast kernel (8 rays)"]
    print(f"batch per robot-step / bare ray-cast kernel: {per_robot:.2f}x")
    indexed = med["compiled batch (per robot)"] / med["indexed ray cast (8 rays, loop's)"]
    print(f"batch per robot-step / indexed ray cast (the loop's): {indexed:.2f}x")
    print(f"load at the end: {os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main()
