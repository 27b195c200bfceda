"""The executable supervisor: raw sonar readings and goal in, state and (v, omega) out.

The decision comes from the rule tree compiled by ``nav_impl.compile``; invalid readings are
caught by the tree's own guard (Pause), so nothing in the control loop raises on bad data.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from nav_impl.compile import CompiledTree, compile_tree
from nav_impl.geometry import clipped_distance, goal_polar
from nav_impl.policy import DirectionPolicy, policy
from nav_impl.regions import region_minima
from spec.errors import InputError
from spec.params import Params
from spec.rules import State
from spec.supervisor import supervisor_tree


@dataclass(frozen=True)
class Decision:
    """One control step's result; D values of invalid readings are NaN."""

    state: State
    leaf: str
    D: tuple[float, ...]
    DL: float
    DC: float
    DR: float
    Dmin: float
    invalid: tuple[int, ...]
    rho_m: float
    xi_rad: float
    v_mps: float
    omega_radps: float


def invalid_readings(d: Sequence[float]) -> tuple[int, ...]:
    """Indices of readings that are NaN, infinite or negative."""
    return tuple(i for i, x in enumerate(d) if not (0.0 <= x < math.inf))


@lru_cache(maxsize=64)
def compiled(variant: str, params: Params) -> CompiledTree:
    """The guarded tree of ``variant`` compiled at ``params`` (cached: params are frozen)."""
    return compile_tree(supervisor_tree(variant, params), params)


@dataclass(frozen=True)
class Controller:
    """A variant at a parameter set with a velocity law and a direction policy."""

    variant: str
    params: Params
    law: str = "eq16"
    policy_name: str = "sector"

    @property
    def tree(self) -> CompiledTree:
        """The compiled rule tree."""
        return compiled(self.variant, self.params)

    @property
    def policy(self) -> DirectionPolicy:
        """The direction policy object."""
        return policy(self.policy_name)

    def decide(self, readings: Sequence[float], rho_m: float = math.inf, xi_rad: float = 0.0) -> Decision:
        """Decide one step from raw readings (Table 1 order), goal distance and goal bearing."""
        n = len(self.params.sensors)
        if len(readings) != n:
            raise InputError(f"ranges={list(readings)!r}: expected {n} readings, got {len(readings)}")
        d = [float(x) for x in readings]
        leaf_idx = self.tree.scalar(d, float(rho_m))
        state = self.tree.leaf_states[leaf_idx]
        bad = invalid_readings(d)
        with np.errstate(invalid="ignore"):
            D = clipped_distance(np.where(np.isin(np.arange(n), bad), np.nan, d), self.params)
        m = region_minima(D, self.params)
        v, w = self.policy.command(state, xi_rad, rho_m, float(m.Dmin), self.params, self.law)
        return Decision(
            state=state,
            leaf=self.tree.leaf_paths[leaf_idx],
            D=tuple(float(x) for x in D),
            DL=float(m.DL),
            DC=float(m.DC),
            DR=float(m.DR),
            Dmin=float(m.Dmin),
            invalid=bad,
            rho_m=float(rho_m),
            xi_rad=float(xi_rad),
            v_mps=v,
            omega_radps=w,
        )

    def decide_pose(self, readings: Sequence[float], pose: Sequence[float], goal: Sequence[float]) -> Decision:
        """Decide with the goal given in the world frame and the robot's pose (Eq. 8)."""
        rho, _, xi = goal_polar(np.asarray(pose, dtype=float), np.asarray(goal, dtype=float))
        return self.decide(readings, float(rho), float(xi))

    def states(self, d: np.ndarray, rho: np.ndarray | float = math.inf) -> np.ndarray:
        """Batched state codes for raw readings d[B, N]."""
        return self.tree.batch_states(d, rho)
