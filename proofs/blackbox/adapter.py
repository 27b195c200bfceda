"""A black-box function in the reference closed loop (``nav_impl.sim.episode``).

The reference ``run_episode`` asks its controller ``decide(readings, rho, xi)`` and reads
``params``, ``v_mps``, ``omega_radps`` and ``state`` back; the function wants the goal and the
pose. The adapter knows the goal and follows the pose the loop holds by the loop's own motion
(``arc_pose`` of the previous pose and command, exactly as ``closed_loop_step`` advances it), so
the function sees the simulator's pose bit for bit (tested against ``Episode.poses``). The
compiled numba loop (``nav_impl.fast``) cannot call arbitrary Python, so a black box runs in the
reference simulator: about 100x slower per step than a built-in controller's compiled loop.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from nav_impl.controller import Decision
from nav_impl.sim.deadlock import Limits
from nav_impl.sim.episode import Episode, run_episode
from nav_impl.sim.kinematics import Pose, arc_pose
from nav_impl.sim.sonar import SonarModel
from nav_impl.sim.world import World
from proofs.blackbox.function import BlackBox, as_call
from spec.params import Params
from spec.rules import State


def command_state(v: float, omega: float) -> State:
    """The state a command looks like (a black box has no supervisor state; the episode records one)."""
    if v > 0.0:
        return State.Forward
    if v < 0.0:
        return State.Backward
    if omega > 0.0:
        return State.TurnLeft
    if omega < 0.0:
        return State.TurnRight
    return State.Pause


class BlackBoxController:
    """The loop's controller interface over a black box, for one episode from ``start`` to ``goal``
    (it keeps the pose between calls: make a new one per episode)."""

    def __init__(self, box: BlackBox, start: Pose, goal: Sequence[float]) -> None:
        self.box = box
        self.params: Params = box.params
        self.goal = (float(goal[0]), float(goal[1]))
        self.pose: Pose = (float(start[0]), float(start[1]), float(start[2]))
        self.seen: list[Pose] = []

    @property
    def initial_memory(self) -> tuple[float, ...]:
        """A black box keeps whatever state it has to itself: the loop carries none for it."""
        return ()

    def decide(
        self, readings: Sequence[float], rho_m: float = math.inf, xi_rad: float = 0.0, memory: Sequence[float] | None = None
    ) -> Decision:
        """The function's command at the loop's current pose (``ControllerFault`` propagates: it ends the episode)."""
        self.seen.append(self.pose)
        v, w = self.box.command(as_call(readings, self.goal, self.pose))
        nan = math.nan
        n = len(readings)
        dec = Decision(command_state(v, w), "black box", (nan,) * n, nan, nan, nan, nan, (), rho_m, xi_rad, v, w)
        self.pose = arc_pose(self.pose, v, w, self.params.period_s)
        return dec


def run_black_box(
    box: BlackBox,
    world: World,
    start: Pose,
    goal: Sequence[float],
    sonar: SonarModel,
    *,
    seed: int = 0,
    limits: Limits | None = None,
) -> Episode:
    """One reference-simulator episode driven by the black box (``run_episode``'s arguments)."""
    adapter = BlackBoxController(box, start, goal)
    return run_episode(adapter, world, start, goal, sonar, seed=seed, limits=limits)  # type: ignore[arg-type]


__all__ = ["BlackBoxController", "command_state", "run_black_box"]
