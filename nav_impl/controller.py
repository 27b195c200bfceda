"""The executable supervisor: raw sonar readings and goal in, state and (v, omega) out.

Everything comes from the pipeline of ``spec.pipeline`` compiled by ``nav_impl.compile``: Eq. 5
distances, region minima, the invalid-reading guard (Pause), the tree, the direction policy and
the velocity law, scaled by the tree's own D_min. Nothing is recomputed here, and nothing in the
control loop raises on bad data.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from nav_impl.compile import CompiledPipeline, CompiledTree, compile_pipeline, compile_tree
from nav_impl.geometry import goal_polar
from spec.errors import InputError
from spec.params import Params
from spec.pipeline import pipeline
from spec.rules import State
from spec.substitution import on_change
from spec.supervisor import supervisor_tree


@dataclass(frozen=True)
class Decision:
    """One control step's result; D values of invalid readings are NaN; ``memory`` is what a
    stateful controller remembers for its next step (empty for a memoryless one)."""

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
    memory: tuple[float, ...] = ()


@lru_cache(maxsize=64)
def compiled(variant: str, params: Params) -> CompiledTree:
    """The guarded tree of ``variant`` compiled at ``params`` (cached: params are frozen)."""
    return compile_tree(supervisor_tree(variant, params), params)


@lru_cache(maxsize=64)
def compiled_pipeline(variant: str, params: Params, law: str, policy: str) -> CompiledPipeline:
    """The whole decision of ``variant`` compiled at ``params`` with a law and a policy (cached)."""
    return compile_pipeline(pipeline(variant, params, law, policy), params)


# A substitution (spec.substitution) changes what a variant compiles to: forget the old forms.
on_change(compiled.cache_clear)
on_change(compiled_pipeline.cache_clear)


@dataclass(frozen=True)
class Controller:
    """A variant at a parameter set with a velocity law and a direction policy."""

    variant: str
    params: Params
    law: str = "eq16"
    policy_name: str = "sector"

    @property
    def program(self) -> CompiledPipeline:
        """The compiled pipeline."""
        return compiled_pipeline(self.variant, self.params, self.law, self.policy_name)

    @property
    def tree(self) -> CompiledTree:
        """The compiled rule tree."""
        return self.program.tree

    @property
    def initial_memory(self) -> tuple[float, ...]:
        """What the controller remembers before its first step (empty for a memoryless one)."""
        return self.program.initial_memory

    def decide(
        self, readings: Sequence[float], rho_m: float = math.inf, xi_rad: float = 0.0, memory: Sequence[float] | None = None
    ) -> Decision:
        """Decide one step from raw readings (Table 1 order), goal distance and goal bearing, and
        what the controller remembered from its previous step (its initial memory when None)."""
        n = len(self.params.sensors)
        if len(readings) != n:
            raise InputError(f"ranges={list(readings)!r}: expected {n} readings, got {len(readings)}")
        r = self.program.run([float(x) for x in readings], float(rho_m), float(xi_rad), memory)
        DL, DC, DR, Dmin = r.reported[n:]
        return Decision(
            state=self.tree.leaf_states[r.leaf],
            leaf=self.tree.leaf_paths[r.leaf],
            D=r.reported[:n],
            DL=DL,
            DC=DC,
            DR=DR,
            Dmin=Dmin,
            invalid=tuple(i for i, bad in enumerate(r.invalid) if bad),
            rho_m=float(rho_m),
            xi_rad=float(xi_rad),
            v_mps=r.v_mps,
            omega_radps=r.omega_radps,
            memory=r.memory,
        )

    def decide_pose(
        self, readings: Sequence[float], pose: Sequence[float], goal: Sequence[float], memory: Sequence[float] | None = None
    ) -> Decision:
        """Decide with the goal given in the world frame and the robot's pose (Eq. 8)."""
        rho, _, xi = goal_polar(np.asarray(pose, dtype=float), np.asarray(goal, dtype=float))
        return self.decide(readings, float(rho), float(xi), memory)

    def states(self, d: np.ndarray, rho: np.ndarray | float = math.inf) -> np.ndarray:
        """Batched state codes for raw readings d[B, N]."""
        return self.tree.leaf_codes[self.program.batch(d, rho).leaf]
