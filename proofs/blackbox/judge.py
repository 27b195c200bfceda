"""The command-level catalogue (``spec.commands``) judged on one concrete call of a black box.

The premises and violations are ``proofs.smt.command``'s own numpy atoms (the ones that judge the
built-in pipelines), over the readings and over Eq. 8's (rho, xi) of the goal and the pose as the
simulator computes them (``goal_polar_scalar``). ``CMD-PAUSE-STOP`` is about the supervisor's
Pause state, which a black box does not have: it does not apply.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from nav_impl.sim.episode import goal_polar_scalar
from proofs.blackbox.function import Call
from proofs.smt.command import _NumpyFace
from spec.commands import CATALOGUE, CommandProperty, Forbid
from spec.params import Params

#: Why a catalogue property does not apply to a black box.
NOT_APPLICABLE = {"pause": "its premise is the supervisor's Pause state, and a black box has no state"}


def applies(prop: CommandProperty) -> str:
    """Why ``prop`` does not apply to a black box ("" when it does)."""
    return next((NOT_APPLICABLE[a] for f in prop.forbids for a in f.premise if a in NOT_APPLICABLE), "")


def black_box_properties() -> tuple[CommandProperty, ...]:
    """The catalogue's properties that apply to a black box, in catalogue order."""
    return tuple(p for p in CATALOGUE if not applies(p))


@lru_cache(maxsize=16)
def face(params: Params) -> _NumpyFace:
    """The numpy atoms at ``params``."""
    return _NumpyFace(params)


@dataclass(frozen=True)
class Judgement:
    """One call judged against one question: did the premise hold, was the command forbidden."""

    premise: bool
    violated: bool
    rho_m: float
    xi_rad: float


def judge(params: Params, forbid: Forbid, call: Call, command: tuple[float, float]) -> Judgement:
    """Whether ``call`` meets ``forbid``'s premise and ``command`` is the forbidden one."""
    f = face(params)
    rho, xi = goal_polar_scalar(call.pose, call.goal)
    d, r, x = np.array([call.readings], dtype=float), np.array([rho]), np.array([xi])
    held = all(bool(f.premise(atom, d, r, x)[0]) for atom in forbid.premise)
    bound = f.bound(d) if forbid.violation == "v-over-scaled" else None
    bad = bool(f.violation(forbid.violation, np.array([command[0]]), np.array([command[1]]), x, bound)[0])
    return Judgement(held, held and bad, rho, xi)


__all__ = ["NOT_APPLICABLE", "Judgement", "applies", "black_box_properties", "face", "judge"]
