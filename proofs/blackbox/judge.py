"""The command-level catalogue (``spec.commands``) judged on one concrete call of a black box.

The judgement is ``proofs.smt.judge``'s, the one that judges the built-in pipelines, over the
readings and over Eq. 8's (rho, xi) of the goal and the pose as the simulator computes them
(``goal_polar_scalar``). ``CMD-PAUSE-STOP`` is about the supervisor's
Pause state, which a black box does not have: it does not apply.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from nav_impl.sim.episode import goal_polar_scalar
from proofs.blackbox.function import Call
from proofs.smt import judge as command_judge
from spec.commands import CATALOGUE, CommandProperty, Forbid
from spec.params import Params

#: Why a catalogue property does not apply to a black box.
NOT_APPLICABLE = {"pause": "its premise is the supervisor's Pause state, and a black box has no state"}


def applies(prop: CommandProperty) -> str:
    """Why ``prop`` does not apply to a black box ("" when it does)."""
    return next((NOT_APPLICABLE[a] for f in prop.forbids for a in f.premise if a in NOT_APPLICABLE), "")


def not_applicable() -> tuple[tuple[str, str], ...]:
    """(id, why) of each catalogue property that does not apply to a black box."""
    return tuple((p.id, why) for p in CATALOGUE if (why := applies(p)))


def black_box_properties() -> tuple[CommandProperty, ...]:
    """The catalogue's properties that apply to a black box, in catalogue order."""
    return tuple(p for p in CATALOGUE if not applies(p))


@dataclass(frozen=True)
class Judgement:
    """One call judged against one question: did the premise hold, was the command forbidden."""

    premise: bool
    violated: bool
    rho_m: float
    xi_rad: float


def judge(params: Params, forbid: Forbid, call: Call, command: tuple[float, float]) -> Judgement:
    """Whether ``call`` meets ``forbid``'s premise and ``command`` is the forbidden one."""
    rho, xi = goal_polar_scalar(call.pose, call.goal)
    d, r, x = np.array([call.readings], dtype=float), np.array([rho]), np.array([xi])
    v, w = np.array([command[0]]), np.array([command[1]])
    j = command_judge.judge(command_judge.numpy_atoms(params), forbid, d, r, x, v, w)
    return Judgement(bool(j.premise[0]), bool(j.violated[0]), rho, xi)


__all__ = ["NOT_APPLICABLE", "Judgement", "applies", "black_box_properties", "judge", "not_applicable"]
