"""Robustness of an episode: how far it stayed from failing (larger is safer, at most 0 has failed).

As in signal-temporal-logic falsifiers (S-TaLiRo, VerifAI), the search minimises a robustness
value instead of waiting for a failure to turn up by chance. For collisions it is the clearance
that would be left after ``REACTION_S`` more seconds at the forward speed of each tick,
``min_k(c_k - max(v_k, 0) * REACTION_S)`` in metres: it folds the minimum clearance and the time
to contact (``c_k / v_k``) into one number, and is at most 0 once the footprint touches. For
deadlocks it combines the longest stagnation with the progress made toward the goal.
"""

from __future__ import annotations

import math

import numpy as np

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


__all__ = ["FAR_M", "REACTION_S", "collision_robustness", "deadlock_robustness", "goal_progress"]
