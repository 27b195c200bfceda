"""Robustness of an episode: how far it stayed from failing (larger is safer, at most 0 has failed).

As in signal-temporal-logic falsifiers (S-TaLiRo, VerifAI), the search minimises a robustness
value instead of waiting for a failure to turn up by chance. The campaigns
(``proofs.fuzz.campaign``) drive down ``contact_robustness`` for collisions (the minimum
clearance, shrunk by the time to contact and by what the sonar did not see; 0 exactly at a
contact) and ``deadlock_robustness`` for deadlocks (the margin to the deadlock rules times one plus
the goal progress; 0 exactly when a rule fired). ``collision_robustness``, the clearance that would
be left after ``REACTION_S`` more seconds at each tick's forward speed, ranks the Monte-Carlo
campaigns' worst episodes.

The planted failure classes (``proofs.fuzz.planted``) use robustness values that are at most 0
*exactly* when the episode fails, so that a search can stop on the sign: the least clearance
(``clearance_robustness``: 0 at a contact, above the contact tolerance otherwise), the margin to the
deadlock rules (``deadlock_margin``: how far the stagnation and the stall fell short of firing them,
0 when one fired) and, for a trap, the robustness of "deadlocked while in the trap", which points
first toward the trap and then into it (``trap_robustness``).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import replace

import numpy as np

from nav_impl.geometry import Array
from nav_impl.sim.deadlock import DeadlockMonitor, Limits, ticks
from nav_impl.sim.episode import Episode

#: Seconds of look-ahead in the collision robustness (about five control periods).
REACTION_S = 0.5
#: Clearance robustness of an episode that never came near anything (empty worlds: infinite).
FAR_M = 100.0


def collision_robustness(episode: Episode) -> float:
    """``min_k(clearance_k - max(v_k, 0) * REACTION_S)`` in metres; at most 0 after a contact."""
    c = np.minimum(episode.clearance_m, FAR_M)  # one row per tick and the final one (0 at a contact)
    v = np.maximum(episode.commands[:, 0], 0.0)  # one row per tick
    return float(min(np.min(c), np.min(c[: len(v)] - v * REACTION_S, initial=FAR_M)))


def goal_progress(episode: Episode, goal: tuple[float, float]) -> float:
    """The fraction of the start's goal distance the episode ever closed, in [0, 1]."""
    gx, gy = goal
    rho = np.hypot(gx - episode.poses[:, 0], gy - episode.poses[:, 1])
    rho0 = float(rho[0])
    return 1.0 if rho0 <= 0.0 else float(np.clip((rho0 - float(np.min(rho))) / rho0, 0.0, 1.0))


#: Weight of the unseen free space in ``clearance_robustness`` (per metre).
BLIND_WEIGHT_PER_M = 2.0


def clearance_robustness(episode: Episode, range_max_m: float) -> float:
    """``min_k c_k / (1 + BLIND_WEIGHT_PER_M * u_k)``: the footprint clearance ``c_k`` of each tick,
    shrunk by how much farther the nearest reading of that tick's scan reported free space than the
    clearance was (``u_k = max(0, min_i d_ik - c_k)``, up to range_max: the blind-gap exposure).
    It is 0 at a contact and positive otherwise, and it prefers close calls the sonar did not see,
    which is where a collision of a reactive controller comes from."""
    c = np.minimum(episode.clearance_m, FAR_M)
    n = len(episode.readings)
    if n == 0:
        return float(np.min(c))
    seen = np.nan_to_num(np.min(np.asarray(episode.readings, dtype=float), axis=1), nan=range_max_m, posinf=range_max_m)
    unseen = np.clip(np.minimum(seen, range_max_m) - c[:n], 0.0, range_max_m)
    return float(min(np.min(c[:n] / (1.0 + BLIND_WEIGHT_PER_M * unseen)), np.min(c[n:], initial=FAR_M)))


def contact_robustness(episode: Episode, range_max_m: float) -> float:
    """``clearance_robustness`` with each tick's clearance also shrunk by its time to contact at that
    tick's forward speed (``c_k * min(1, tau_k / REACTION_S)``, ``tau_k = c_k / v_k``): the minimum
    clearance, the time to contact and the blind-gap exposure in one value, 0 at a contact and
    positive otherwise, which the collision campaigns drive down."""
    c = np.minimum(episode.clearance_m, FAR_M)
    n = len(episode.commands)
    v = np.maximum(episode.commands[:, 0], 0.0) if n else np.empty(0)
    hurry = np.minimum(1.0, c[:n] / np.maximum(v * REACTION_S, 1e-12))
    shrunk = replace(episode, clearance_m=np.concatenate([c[:n] * hurry, c[n:]]))
    return clearance_robustness(shrunk, range_max_m)


def deadlock_robustness(episode: Episode, goal: tuple[float, float], limits: Limits, period_s: float) -> float:
    """``deadlock_margin * (1 + goal_progress)``: 0 exactly when a deadlock rule fired; otherwise
    lower the nearer the episode came to firing one (stagnation, stall) and the less of the goal
    distance it closed, which the deadlock campaigns drive down."""
    value = deadlock_margin(episode, goal, limits, period_s) * (1.0 + goal_progress(episode, goal))
    return value if math.isfinite(value) else 0.0


#: Weight of the distance to a trap in ``trap_robustness`` (per metre): 0.5 m from the trap weighs
#: as much as a whole deadlock margin.
TRAP_WEIGHT_PER_M = 2.0
#: The distance weight of a Pause trap: a stall in Pause just outside the passage (the robot stops
#: at its mouth, 0.2-0.3 m out) weighs about as much as driving through it near a wall, so such
#: stalls are no deeper basins than the near misses inside.
PAUSE_TRAP_WEIGHT_PER_M = 6.0
#: Weight (per metre) of the nearest echo of each tick not in Pause, in a Pause trap's margin: how
#: far the robot was from the Pause guard while it moved, not only whether it stalled.
PAUSE_GAP_WEIGHT_PER_M = 1.0


def deadlock_margins(
    episode: Episode, goal: tuple[float, float], limits: Limits, period_s: float, *, stall_state: str | None = None
) -> Array:
    """Per control tick, ``1 - max(stagnation / window, stall / stall_s)`` in [0, 1] (both in ticks),
    replaying the episode's deadlock monitor: 0 exactly at the tick a deadlock rule fired. With
    ``stall_state`` only stalls all spent in that state count (a stall in Pause): 0 exactly when one
    reached ``stall_s``."""
    gx, gy = goal
    x0, y0 = float(episode.poses[0, 0]), float(episode.poses[0, 1])
    monitor = DeadlockMonitor(limits, period_s, float(np.hypot(gx - x0, gy - y0)))
    stall_ticks = ticks(limits.stall_s, period_s) if limits.stall_s > 0 else 0
    window_ticks = ticks(limits.progress_window_s, period_s)
    out = np.empty(len(episode.commands))
    run = 0
    for k, ((v, w), state) in enumerate(zip(episode.commands, episode.states)):
        x, y = float(episode.poses[k, 0]), float(episode.poses[k, 1])
        monitor.update(k, float(np.hypot(gx - x, gy - y)), float(v), float(w))
        if stall_state is not None:
            run = run + 1 if monitor.still and state == stall_state else 0
            filled = run / stall_ticks if stall_ticks else 0.0
        else:
            filled = max((k - monitor.anchor_tick) / window_ticks, monitor.still / stall_ticks if stall_ticks else 0.0)
        out[k] = max(0.0, 1.0 - filled)
    return out


def deadlock_margin(
    episode: Episode, goal: tuple[float, float], limits: Limits, period_s: float, *, stall_state: str | None = None
) -> float:
    """The least of ``deadlock_margins``: 0 exactly when a deadlock rule fired (1 for an episode of no tick)."""
    return float(np.min(deadlock_margins(episode, goal, limits, period_s, stall_state=stall_state), initial=1.0))


def trap_robustness(
    episode: Episode,
    goal: tuple[float, float],
    distance: Callable[[float, float], float],
    limits: Limits,
    period_s: float,
    *,
    pause: bool,
) -> float:
    """``min_k max(TRAP_WEIGHT_PER_M * distance(p_k), margin_k)``: the robustness of "at some tick the
    robot is in the trap and deadlocked" (of a stall in Pause when ``pause``), with ``distance`` of a
    position to the trap in metres and ``margin_k`` from ``deadlock_margins``. 0 exactly when a
    deadlock rule fired while the robot was in the trap; far from the trap it is the weighted
    closest approach, near it the deadlock margin, so it points first toward the trap, then into it.

    For a Pause trap the distance weighs PAUSE_TRAP_WEIGHT_PER_M, and each tick not in Pause adds
    PAUSE_GAP_WEIGHT_PER_M times its nearest echo to the margin (0 in Pause, so the value is still 0
    exactly at a stall in Pause inside): along the trajectory, lower the nearer the robot came to
    the Pause guard while inside, where a stall outside the passage gave no lead into it."""
    margins = deadlock_margins(episode, goal, limits, period_s, stall_state="Pause" if pause else None)
    weight = TRAP_WEIGHT_PER_M
    if pause and len(margins):
        weight = PAUSE_TRAP_WEIGHT_PER_M
        nearest = np.nan_to_num(np.min(np.asarray(episode.readings, dtype=float), axis=1), nan=0.0)
        margins = margins + PAUSE_GAP_WEIGHT_PER_M * np.where(np.array(episode.states) == "Pause", 0.0, nearest)
    near = np.array([weight * float(distance(float(px), float(py))) for px, py in episode.poses[: len(margins), :2]])
    return float(np.min(np.maximum(near, margins), initial=FAR_M))


__all__ = [
    "BLIND_WEIGHT_PER_M",
    "FAR_M",
    "REACTION_S",
    "clearance_robustness",
    "collision_robustness",
    "contact_robustness",
    "PAUSE_GAP_WEIGHT_PER_M",
    "PAUSE_TRAP_WEIGHT_PER_M",
    "TRAP_WEIGHT_PER_M",
    "deadlock_margin",
    "deadlock_margins",
    "deadlock_robustness",
    "goal_progress",
    "trap_robustness",
]
