"""Simulator mutants: slips in the falsification harness, a check on the harness itself.

Each mutant is one slip an engineer could make in the simulator, applied to every copy of it the
campaigns run: the reference (``nav_impl.sim``, whose names are rebound in every module that
imported them) and the compiled loop (``nav_impl.fast``: the kernels' text, which
``nav_impl.fast.jit`` compiles, is edited before it is compiled, so the mutated loop is another
module with its own cache). A mutant whose text edit no longer matches the kernels is an error,
never a silent no-op. Only the harness's own checks (``proofs.fuzz.harness``, inside ``check``)
count as oracles for them; the project's pytest suite does not.
"""

from __future__ import annotations

import hashlib
import math
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

import numpy as np

from spec.errors import NavproofError
from spec.params import Params

Pose = tuple[float, float, float]


class StaleMutantError(NavproofError, LookupError):
    """A simulator mutant's edit no longer matches the code it mutates."""


def _euler(pose: Pose, v_mps: float, omega_radps: float, t_s: float) -> Pose:
    """One explicit Euler step in place of the exact arc."""
    x, y, th = pose
    return (x + v_mps * t_s * math.cos(th), y + v_mps * t_s * math.sin(th), th + omega_radps * t_s)


def _endpoint_contact(
    world: Any, fp: Any, pose: Pose, v: float, w: float, period: float, c0: float, c1: float, tol: float
) -> Any:
    """The collision test at the ends of the period only (the swept search skipped)."""
    from nav_impl.sim.collision import Contact, clearance
    from nav_impl.sim.kinematics import arc_pose

    for t, c in ((0.0, c0), (period, c1)):
        if c <= tol:
            p = arc_pose(pose, v, w, t)
            return Contact(t, p, clearance(world, fp, p, solid=False)[1])
    return None


@lru_cache(maxsize=8)
def _centred_mounts(params: Params) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Every sonar cast from the robot's centre instead of its Table 1 mount."""
    s = params.sensors.sonars
    a = np.array([p.delta_rad for p in s])
    zero = np.zeros(len(s))
    return zero, zero.copy(), np.cos(a), np.sin(a)


@dataclass(frozen=True)
class SimMutant:
    """One slip in the simulator: names rebound in the reference modules, text edits of the kernels."""

    operator: str
    description: str
    rebind: tuple[tuple[str, str, Callable[..., Any]], ...]  # (module, name, replacement)
    kernel_edits: tuple[tuple[str, str], ...]  # (text, replacement): every occurrence, at least one

    @property
    def id(self) -> str:
        """Stable across runs: the operator and a digest of the slip."""
        digest = hashlib.sha1(f"sim|{self.operator}|{self.description}".encode()).hexdigest()[:8]
        return f"MUT-SIM-{self.operator.upper()}-{digest}"

    @property
    def line(self) -> str:
        """The mutant in one line."""
        return f"simulator: {self.description}"

    def kernels(self, text: str) -> str:
        """The kernels' text with this slip."""
        for old, new in self.kernel_edits:
            if old not in text:
                raise StaleMutantError(f"mutant={self.id!r}: kernel text {old.strip()[:60]!r} not found")
            text = text.replace(old, new)
        return text

    @contextmanager
    def applied(self) -> Iterator[None]:
        """The simulator with this slip, in this process, for the duration of the block."""
        import importlib

        from nav_impl.fast import jit

        saved: list[tuple[Any, str, Any]] = []
        for module, name, new in self.rebind:
            mod = importlib.import_module(module)
            if not hasattr(mod, name):
                raise StaleMutantError(f"mutant={self.id!r}: {module}.{name} not found")
            saved.append((mod, name, getattr(mod, name)))
            setattr(mod, name, new)
        source = jit.source

        def mutated(program: Any) -> str:
            from nav_impl.fast import kernels

            original = source(program)
            with open(kernels.__file__, encoding="utf-8") as f:
                text = f.read()
            return original.replace(text, self.kernels(text), 1)

        jit.source = mutated
        try:
            yield
        finally:
            jit.source = source
            for mod, name, old in reversed(saved):
                setattr(mod, name, old)


_ARC = """    mid = th + half
    return x + chord * math.cos(mid), y + chord * math.sin(mid), th + w * t"""
_MOUNT = "bx, by, bc, bs = mount[k, 0], mount[k, 1], mount[k, 2], mount[k, 3]"

#: The simulator mutants: the kinematics, the collision sweep and the sonar origin.
SIM_MUTANTS = (
    SimMutant(
        "kinematics",
        "an explicit Euler step instead of the exact arc (Eq. 2)",
        (
            ("nav_impl.sim.kinematics", "arc_pose", _euler),
            ("nav_impl.sim.episode", "arc_pose", _euler),
            ("nav_impl.sim.collision", "arc_pose", _euler),
            ("nav_impl.fast.vector", "arc_pose", _euler),
        ),
        ((_ARC, "    return x + v * t * math.cos(th), y + v * t * math.sin(th), th + w * t"),),
    ),
    SimMutant(
        "collision-sweep",
        "the swept collision check skipped: contact tested at the ends of each period only",
        (
            ("nav_impl.sim.collision", "first_contact", _endpoint_contact),
            ("nav_impl.sim.episode", "first_contact", _endpoint_contact),
            ("nav_impl.fast.vector", "first_contact", _endpoint_contact),
        ),
        (("    top = 1\n    evaluations = 0\n", "    top = 0\n    evaluations = 0\n"),),
    ),
    SimMutant(
        "sonar-origin",
        "every sonar cast from the robot's centre instead of its Table 1 mount",
        (("nav_impl.sim.sonar", "_mounts", _centred_mounts), ("nav_impl.fast.vector", "_mounts", _centred_mounts)),
        ((_MOUNT, "bx, by, bc, bs = 0.0, 0.0, mount[k, 2], mount[k, 3]"),),
    ),
)


__all__ = ["SIM_MUTANTS", "SimMutant", "StaleMutantError"]
