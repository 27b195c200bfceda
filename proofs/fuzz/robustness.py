"""Robustness of an episode: how far it stayed from failing (larger is safer, at most 0 has failed).

As in signal-temporal-logic falsifiers (S-TaLiRo, VerifAI), the search minimises a robustness
value instead of waiting for a failure to turn up by chance. For collisions it is the clearance
that would be left after ``REACTION_S`` more seconds at the forward speed of each tick,
``min_k(c_k - max(v_k, 0) * REACTION_S)`` in metres: it folds the minimum clearance and the time
to contact (``c_k / v_k``) into one number, and is at most 0 once the footprint touches. For
deadlocks it combines the longest stagnation with the progress made toward the goal.

The planted failure classes (``proofs.fuzz.planted``) use robustness values that are at most 0
*exactly* when the episode fails, so that a search can stop on the sign: the least clearance
(``clearance_robustness``: 0 at a contact, above the contact tolerance otherwise), the margin to the
deadlock rules (``deadlock_margin``: how far the longest stagnation and the longest stall fell short
of firing them, 0 when one fired) and, for a trap, that margin plus how far from the trap the
episode ended (``trap_robustness``).
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from nav_impl.sim.deadlock import Limits, ticks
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


def deadlock_robustness(episode: Episode, goal: tuple[float, float], window_s: float) -> float:
    """``1 - stagnation / window`` plus half the goal progress: low when the robot stagnates long
    and gets nowhere (a deadlock has stagnated the whole ``window_s``)."""
    stagnant = min(episode.stagnation_s / window_s, 1.0) if window_s > 0 else 1.0
    value = (1.0 - stagnant) + 0.5 * goal_progress(episode, goal)
    return value if math.isfinite(value) else 0.0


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


def _longest_still(episode: Episode, limits: Limits, state: str | None) -> int:
    """The longest run of control ticks whose command held still (in ``state`` only, unless None)."""
    cmd = episode.commands
    still = (np.abs(cmd[:, 0]) <= limits.still_v_mps) & (np.abs(cmd[:, 1]) <= limits.still_omega_radps)
    if state is not None:
        still &= np.array([s == state for s in episode.states], dtype=bool)
    longest = run = 0
    for flag in still:
        run = run + 1 if flag else 0
        longest = max(longest, run)
    return longest


def deadlock_margin(episode: Episode, limits: Limits, period_s: float, *, stall_state: str | None = None) -> float:
    """``1 - max(stagnation / window, stall / stall_s)`` in [0, 1], both in control ticks: 0 exactly
    when a deadlock rule fired. With ``stall_state`` only the stall rule counts, and only stalls in
    that state (a stall in Pause): 0 exactly when such a stall reached ``stall_s``."""
    dt = period_s
    stall_ticks = ticks(limits.stall_s, dt) if limits.stall_s > 0 else 0
    stall = _longest_still(episode, limits, stall_state) / stall_ticks if stall_ticks else 0.0
    if stall_state is not None:
        return float(max(0.0, 1.0 - stall))
    stagnation = round(episode.stagnation_s / dt) / ticks(limits.progress_window_s, dt)
    return float(max(0.0, 1.0 - max(stagnation, stall)))


def trap_robustness(
    episode: Episode, distance: Callable[[float, float], float], limits: Limits, period_s: float, *, pause: bool
) -> float:
    """The mean of how near the episode ever came to the trap and how near it ended (``distance`` of
    a position to the trap, metres) plus its ``deadlock_margin`` (of a stall in Pause when ``pause``):
    0 exactly when it ended deadlocked in the trap."""
    x, y, _ = episode.final_pose
    end = float(distance(x, y))
    closest = min(end, min(float(distance(px, py)) for px, py in episode.poses[:, :2]))
    margin = deadlock_margin(episode, limits, period_s, stall_state="Pause" if pause else None)
    return 0.5 * (closest + end) + margin


__all__ = [
    "BLIND_WEIGHT_PER_M",
    "FAR_M",
    "REACTION_S",
    "clearance_robustness",
    "collision_robustness",
    "deadlock_margin",
    "deadlock_robustness",
    "goal_progress",
    "trap_robustness",
]
