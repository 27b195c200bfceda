"""Episode limits and the deadlock definition, with every threshold a parameter.

An episode that has not reached the goal (rho > goal_tol_m at a control tick) is in
**deadlock** at tick k when either

1. **stall**: for the last ``stall_s`` seconds (a whole number of ticks, rounded up) every
   command kept |v| <= ``still_v_mps`` and |omega| <= ``still_omega_radps``: the robot holds
   still (Pause, NoRule, or a command that rounds to nothing) away from the goal (``stall_s``
   = 0 turns this rule off); or
2. **no progress**: the best goal distance so far has not dropped by ``progress_m`` below the
   best distance it had ``progress_window_s`` seconds ago or more. Precisely: an anchor starts
   at tick 0 at the initial rho; whenever the best distance falls at least ``progress_m`` below
   the anchor's distance the anchor moves to that tick and distance; deadlock when the anchor
   is ``progress_window_s`` seconds old. This catches limit cycles (a robot circling or
   oscillating between TurnLeft and TurnRight revisits the same poses without getting closer)
   and endless wandering alike.

An episode that reaches ``time_limit_s`` without any outcome is a **timeout**. A contact closer
than ``contact_tol_m`` between footprint and obstacle is a **collision**.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from typing import Any

from spec.errors import InputError
from spec.ranges import check_fields

_RANGES: dict[str, tuple[float, float]] = {
    "time_limit_s": (0.1, 3600.0),
    "stall_s": (0.0, 3600.0),
    "still_v_mps": (0.0, 1.0),
    "still_omega_radps": (0.0, 1.0),
    "progress_window_s": (0.1, 3600.0),
    "progress_m": (0.0, 100.0),
    "contact_tol_m": (1e-12, 0.1),
}


@dataclass(frozen=True)
class Limits:
    """How long an episode may run and when it counts as deadlocked (see the module docstring)."""

    time_limit_s: float = 120.0
    stall_s: float = 3.0
    still_v_mps: float = 1e-3
    still_omega_radps: float = 1e-3
    progress_window_s: float = 30.0
    progress_m: float = 0.05
    contact_tol_m: float = 1e-6

    def __post_init__(self) -> None:
        check_fields(self, _RANGES, InputError, prefix="limits.")

    def to_dict(self) -> dict[str, Any]:
        """Plain data for scenario files."""
        return {f.name: getattr(self, f.name) for f in fields(self)}


def ticks(seconds: float, period_s: float) -> int:
    """Whole control ticks covering ``seconds`` (rounded up, robust to float noise)."""
    return max(1, math.ceil(seconds / period_s - 1e-9))


class DeadlockMonitor:
    """Tick-by-tick bookkeeping of the two deadlock rules; also measures the longest stagnation
    (ticks without progress), the quantity a search climbs to find deadlocks."""

    def __init__(self, limits: Limits, period_s: float, rho0_m: float) -> None:
        self.limits = limits
        self.period_s = period_s
        self.stall_ticks = ticks(limits.stall_s, period_s) if limits.stall_s > 0 else 0
        self.window_ticks = ticks(limits.progress_window_s, period_s)
        self.still = 0
        self.best = rho0_m
        self.anchor_rho = rho0_m
        self.anchor_tick = 0
        self.longest = 0

    def update(self, tick: int, rho_m: float, v_mps: float, omega_radps: float) -> str | None:
        """Record the command issued at ``tick`` (goal distance ``rho_m`` then); the deadlock
        rule that fires, or None."""
        lim = self.limits
        self.still = self.still + 1 if (abs(v_mps) <= lim.still_v_mps and abs(omega_radps) <= lim.still_omega_radps) else 0
        self.best = min(self.best, rho_m)
        if self.best <= self.anchor_rho - lim.progress_m:
            self.anchor_rho, self.anchor_tick = self.best, tick
        self.longest = max(self.longest, tick - self.anchor_tick)
        if self.stall_ticks and self.still >= self.stall_ticks:
            return "stall"
        if tick - self.anchor_tick >= self.window_ticks:
            return "no_progress"
        return None

    @property
    def stagnation_s(self) -> float:
        """Longest time so far without progress_m of progress."""
        return self.longest * self.period_s
