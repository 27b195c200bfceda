"""The direction policy: which point (x_k, y_k) each state steers toward (an assumption).

The paper never says which point a state drives toward, nor how the goal bearing xi enters;
navproof's default (listed in the report's assumption ledger) is:

- Forward steers toward the goal bearing xi clamped to the centre sector [-w/2, w/2];
- TurnLeft / TurnRight steer toward the bisector of the left / right sector (+-w);
- Backward steers straight back;
- Pause and NoRule stop: (v, omega) = (0, 0) (NoRule is the fail-safe of a missing rule);

each at ``lookahead_m`` (Forward: no further than the goal), with w the sector width. The
velocity law turns the point into (v, omega), scaled by mu(D_min) of Eq. 15.

The ``paper`` policy differs only in the turns: it steers at bearing +-pi/4, whose arrival
heading phi_d (Eq. 14) is +-pi/2, the value the paper's text names pure rotation; with Eq. 16 a
bisector point (bearing +-w) would get phi_d = +-2w > pi/2 and be driven backward, against the
paper's "only the forward zone was considered, hence phi_d in [-pi/2, pi/2]".

The controller runs the policy as written in ``spec.pipeline`` (the same data, ``STEERING``);
this module is the hand-written numpy reference the generated code is tested against, and what
the symbolic checks of the arc law evaluate.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from nav_impl.velocity import velocity_law
from spec.errors import InputError
from spec.params import Params
from spec.pipeline import STEERING
from spec.rules import State


@dataclass(frozen=True)
class DirectionPolicy:
    """A named, configurable rule from (state, goal, region distances) to a steering point."""

    name: str = "sector"
    forward_uses_goal: bool = True  # False: Forward steers straight ahead
    turn_bearing_rad: float | None = None  # None: the side sector's bisector (the sector width)

    def steering_angle(self, state: State, xi_rad: float, params: Params) -> float | None:
        """The body-frame bearing the state steers toward, or None for a stop."""
        w = params.sector_width_rad
        match state:
            case State.Forward:
                return float(np.clip(xi_rad, -w / 2, w / 2)) if self.forward_uses_goal else 0.0
            case State.TurnLeft:
                return w if self.turn_bearing_rad is None else self.turn_bearing_rad
            case State.TurnRight:
                return -w if self.turn_bearing_rad is None else -self.turn_bearing_rad
            case State.Backward:
                return math.pi
        return None

    def steering_point(self, state: State, xi_rad: float, rho_m: float, params: Params) -> tuple[float, float] | None:
        """(x_k, y_k) in the body frame, or None when the state stops the robot."""
        angle = self.steering_angle(state, xi_rad, params)
        if angle is None:
            return None
        reach = params.lookahead_m
        if state is State.Forward and math.isfinite(rho_m):
            reach = min(reach, max(rho_m, 1e-9))
        if angle == math.pi:  # exactly behind: sin(pi) = 1.2e-16 would leave the x-axis
            return -reach, 0.0
        return reach * math.cos(angle), reach * math.sin(angle)

    def command(self, state: State, xi_rad: float, rho_m: float, d_obs_m: float, params: Params, law: str) -> tuple[float, float]:
        """(v, omega) for a state through the named velocity law."""
        point = self.steering_point(state, xi_rad, rho_m, params)
        if point is None or not math.isfinite(d_obs_m):
            return 0.0, 0.0
        v, w = velocity_law(law)(point[0], point[1], d_obs_m, params)
        return float(v), float(w)


POLICIES = {name: DirectionPolicy(s.name, s.forward_uses_goal, s.turn_bearing_rad) for name, s in STEERING.items()}


def policy(name: str) -> DirectionPolicy:
    """A direction policy by name."""
    if name not in POLICIES:
        raise InputError(f"policy={name!r}: expected one of {', '.join(POLICIES)}")
    return POLICIES[name]
