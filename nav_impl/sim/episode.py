"""Closed-loop episodes: sonar scan, the compiled supervisor, exact arc motion, swept collision.

``closed_loop_step`` is the whole perception-action loop of Fig. 1 for one control period, kept
in one function so that a later change can compile it to fast code; ``run_episode`` repeats it
and classifies the run as ``reached``, ``collision``, ``deadlock`` or ``timeout``
(``nav_impl.sim.deadlock`` defines each threshold).
"""

from __future__ import annotations

import hashlib
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from nav_impl.controller import Controller, Decision
from nav_impl.sim.collision import Contact, Footprint, clearance, first_contact
from nav_impl.sim.deadlock import DeadlockMonitor, Limits, ticks
from nav_impl.sim.kinematics import Pose, arc_pose, wrap
from nav_impl.sim.sonar import SonarModel, scan
from nav_impl.sim.world import Array, World
from spec.errors import InputError

OUTCOMES = ("reached", "collision", "deadlock", "timeout")


@dataclass(frozen=True)
class Loop:
    """Everything a control period needs that does not change during an episode."""

    controller: Controller
    world: World
    footprint: Footprint
    sonar: SonarModel
    goal_xy: tuple[float, float]
    period_s: float
    contact_tol_m: float


@dataclass(frozen=True)
class Step:
    """One control period: what was read and decided, where the robot ended, any contact."""

    readings_m: Array
    decision: Decision
    pose: Pose
    clearance_m: float
    contact: Contact | None


def goal_polar_scalar(pose: Pose, goal_xy: Sequence[float]) -> tuple[float, float]:
    """Eq. 8's (rho, xi) for one pose in scalar IEEE operations (libm hypot and atan2, the floored
    modulo of ``wrap_angle``) that ``nav_impl.fast`` repeats bit for bit; numpy's vectorised
    arctan2 may differ from libm in the last bit on some CPUs, so the loop does not use it."""
    dx, dy = goal_xy[0] - pose[0], goal_xy[1] - pose[1]
    return _hypot(dx, dy), _wrap_angle(_wrap_angle(math.atan2(dy, dx)) - pose[2])


def _hypot(x: float, y: float) -> float:
    """libm's hypot (numpy's; Python's math.hypot rounds differently in the last bit)."""
    return float(np.hypot(x, y))


def _wrap_angle(a: float) -> float:
    """``nav_impl.geometry.wrap_angle`` for one float: (-pi, pi]."""
    w = (a + math.pi) % (2 * math.pi) - math.pi
    return math.pi if w == -math.pi else w


def closed_loop_step(
    loop: Loop, pose: Pose, clearance_m: float, rng: np.random.Generator | None, memory: Sequence[float] | None = None
) -> Step:
    """Scan at ``pose``, decide with the compiled rule tree (from ``memory``, a stateful
    controller's previous ``Decision.memory``; its initial memory when None), drive the arc for
    one period and check the swept footprint against the world (``clearance_m`` is the clearance
    at ``pose``)."""
    d = scan(loop.world, pose, loop.controller.params, loop.sonar, rng)
    rho, xi = goal_polar_scalar(pose, loop.goal_xy)
    dec = loop.controller.decide(d.tolist(), rho, xi, memory)
    nxt = arc_pose(pose, dec.v_mps, dec.omega_radps, loop.period_s)
    c_next, _ = clearance(loop.world, loop.footprint, nxt, solid=False)
    hit = first_contact(
        loop.world, loop.footprint, pose, dec.v_mps, dec.omega_radps, loop.period_s, clearance_m, c_next, loop.contact_tol_m
    )
    return Step(d, dec, nxt, c_next, hit)


@dataclass(frozen=True, eq=False)
class Episode:
    """A finished run: outcome, key numbers and the per-tick record (poses keep theta unwrapped).

    ``times_s``/``poses``/``clearance_m`` have one row per tick plus the final one (the contact
    pose for a collision); ``commands``/``states``/``readings`` one row per control period.
    """

    outcome: str
    reason: str
    time_s: float
    final_pose: Pose
    min_clearance_m: float
    contact: Contact | None
    stagnation_s: float
    times_s: Array
    poses: Array
    clearance_m: Array
    commands: Array
    states: tuple[str, ...]
    readings: Array

    @property
    def ticks(self) -> int:
        """Control periods run."""
        return len(self.states)

    def digest(self) -> str:
        """SHA-256 of the outcome and every recorded float's bits: equal digests mean a bit-for-bit
        identical run."""
        h = hashlib.sha256(self.outcome.encode())
        for a in (self.times_s, self.poses, self.clearance_m, self.commands, self.readings):
            h.update(np.ascontiguousarray(a, dtype=np.float64).tobytes())
        h.update("|".join(self.states).encode())
        return h.hexdigest()

    def summary(self) -> dict[str, Any]:
        """The documented key numbers (JSON-ready)."""
        out: dict[str, Any] = {
            "outcome": self.outcome,
            "reason": self.reason,
            "time_s": self.time_s,
            "final_pose": list(self.final_pose),
            "min_clearance_m": self.min_clearance_m,
            "ticks": self.ticks,
            "stagnation_s": self.stagnation_s,
            "collision": None,
            "digest": self.digest(),
        }
        if self.contact is not None:
            out["collision"] = {
                "time_s": self.contact.time_s,
                "pose": [self.contact.pose[0], self.contact.pose[1], wrap(self.contact.pose[2])],
                "obstacle": self.contact.obstacle,
            }
        return out

    def series(self, max_points: int = 300) -> dict[str, list[float] | list[str]]:
        """Time series for plots, downsampled to at most ``max_points`` (the last tick kept):
        t, x, y, heading (wrapped), v, omega, state."""
        n = len(self.times_s)
        idx = np.unique(np.linspace(0, n - 1, min(n, max_points)).round().astype(int))
        cmd = np.vstack([self.commands, self.commands[-1:] if len(self.commands) else np.zeros((1, 2))])
        states = [*self.states, self.states[-1] if self.states else "Pause"]
        return {
            "t": [float(self.times_s[i]) for i in idx],
            "x": [float(self.poses[i, 0]) for i in idx],
            "y": [float(self.poses[i, 1]) for i in idx],
            "heading": [wrap(float(self.poses[i, 2])) for i in idx],
            "v": [float(cmd[i, 0]) for i in idx],
            "omega": [float(cmd[i, 1]) for i in idx],
            "state": [states[i] for i in idx],
        }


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
    """Run the closed loop from ``start`` until the goal is reached, the footprint touches an
    obstacle, the deadlock rules fire or the time limit passes."""
    limits = limits or Limits()
    params = controller.params
    dt = params.period_s
    gx, gy = float(goal_xy[0]), float(goal_xy[1])
    start = (float(start[0]), float(start[1]), float(start[2]))
    loop = Loop(controller, world, Footprint.of(params), sonar, (gx, gy), dt, limits.contact_tol_m)
    c, owner = clearance(world, loop.footprint, start)
    if c <= limits.contact_tol_m:
        raise InputError(f"start={list(start)!r}: the footprint touches obstacle {owner}")
    rng = np.random.default_rng(seed) if sonar.random else None
    monitor = DeadlockMonitor(limits, dt, _hypot(gx - start[0], gy - start[1]))
    poses, clear, cmds, states, reads = [start], [c], [], [], []
    pose = start
    memory = controller.initial_memory
    outcome, reason, contact, t_end = "timeout", f"no outcome within {limits.time_limit_s:g} s", None, 0.0
    last = ticks(limits.time_limit_s, dt)
    for k in range(last + 1):
        t = k * dt
        rho = _hypot(gx - pose[0], gy - pose[1])
        if rho <= params.goal_tol_m:
            outcome, reason, t_end = "reached", f"rho={rho:.4f} m <= goal_tol_m={params.goal_tol_m:g}", t
            break
        if k == last:
            t_end = t
            break
        step = closed_loop_step(loop, pose, c, rng, memory)
        dec = step.decision
        memory = dec.memory
        cmds.append((dec.v_mps, dec.omega_radps))
        states.append(dec.state.value)
        reads.append(step.readings_m)
        if step.contact is not None:
            hit = step.contact
            contact = Contact(t + hit.time_s, hit.pose, hit.obstacle)
            outcome, t_end = "collision", contact.time_s
            reason = f"footprint touches obstacle {hit.obstacle} at t={contact.time_s:.4f} s in state {dec.state.value}"
            poses.append(hit.pose)
            clear.append(0.0)
            break
        pose, c = step.pose, step.clearance_m
        poses.append(pose)
        clear.append(c)
        why = monitor.update(k, rho, dec.v_mps, dec.omega_radps)
        if why is not None:
            outcome, t_end = "deadlock", (k + 1) * dt
            reason = (
                f"stall: still for {limits.stall_s:g} s in state {dec.state.value}"
                if why == "stall"
                else f"no progress: best rho {monitor.best:.3f} m improved < {limits.progress_m:g} m "
                f"in {limits.progress_window_s:g} s"
            )
            break
    n = len(cmds)
    times = np.array([k * dt for k in range(len(poses))])
    if contact is not None:
        times[-1] = contact.time_s
    final = poses[-1]
    return Episode(
        outcome=outcome,
        reason=reason,
        time_s=t_end,
        final_pose=(final[0], final[1], wrap(final[2])),
        min_clearance_m=float(min(clear)),
        contact=contact,
        stagnation_s=monitor.stagnation_s,
        times_s=times,
        poses=np.array(poses, dtype=float),
        clearance_m=np.array(clear, dtype=float),
        commands=np.array(cmds, dtype=float).reshape(n, 2),
        states=tuple(states),
        readings=np.array(reads, dtype=float).reshape(n, len(params.sensors)),
    )
