"""The falsification harness checked against ground truth it does not compute itself.

A campaign is only as good as the simulator it runs: an Euler step, a collision test at the end
of each period only, or sonar rays cast from the wrong point would make every search answer
about another robot. These obligations run episodes through the loop the campaigns run
(``nav_impl.fast.run_episode``: the compiled loop, or the reference without numba) and compare
what they record with values derived here from first principles:

- ``HARNESS-KINEMATICS``: every recorded pose is Eq. 2 integrated from the pose before under the
  recorded (v, omega), by a fine Runge-Kutta integration of the unicycle (not the closed form);
- ``HARNESS-SONAR-ORIGIN``: every recorded reading is the distance from that sensor's Table 1
  mount, along its axis, to the nearest obstacle (ray-segment and ray-circle intersection);
- ``HARNESS-SWEPT-CONTACT``: a known collision (a thin pole dead ahead, between the two front
  beams, driven into in a straight line) is reported at the instant of first touch, which the
  straight line gives in closed form; a test at the period's end reports it late and too deep.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from functools import partial

import numpy as np

from nav_impl.controller import Controller
from nav_impl.fast import run_episode
from nav_impl.sim.collision import Footprint
from nav_impl.sim.deadlock import Limits
from nav_impl.sim.episode import Episode
from nav_impl.sim.sonar import SonarModel
from nav_impl.sim.world import Circle, Segment, World
from proofs.obligation import Obligation, Outcome
from proofs.records import FuzzWitness
from proofs.results import Verdict
from spec.configs import Config, Selected
from spec.params import Params

#: Runge-Kutta substeps per control period: the integration error is far below TOL_M.
_RK_STEPS = 256
#: Agreement required of a recorded pose or reading with the ground truth (metres).
TOL_M = 1e-7

#: A walled room with poles: the robot turns around them (omega != 0) and every beam meets a wall.
_ROOM = World(
    (
        Segment(-1.0, -1.5, 4.0, -1.5),
        Segment(4.0, -1.5, 4.0, 1.5),
        Segment(4.0, 1.5, -1.0, 1.5),
        Segment(-1.0, 1.5, -1.0, -1.5),
        Circle(1.2, 0.25, 0.15),
        Circle(2.2, -0.35, 0.2),
    )
)
_ROOM_START, _ROOM_GOAL = (0.0, 0.0, 0.3), (3.3, 0.2)

#: The known collision: a 1 cm pole 0.6 m dead ahead, which no front beam sees, on the way to the goal.
_POLE = Circle(0.6, 0.0, 0.01)
_POLE_GOAL = (2.5, 0.0)

_STATEMENTS = {
    "HARNESS-KINEMATICS": "The simulator moves the robot by Eq. 2 exactly: every recorded pose is the unicycle "
    "integrated from the one before under the recorded command.",
    "HARNESS-SONAR-ORIGIN": "The simulated sonar casts from each sensor's Table 1 mount along its axis: every "
    "recorded reading is that ray's distance to the nearest obstacle.",
    "HARNESS-SWEPT-CONTACT": "The simulator reports a collision at the instant of first touch: a pole driven "
    "into in a straight line is hit when the footprint's front first reaches it.",
}


def _unicycle(pose: Sequence[float], v: float, w: float, t: float) -> tuple[float, float, float]:
    """Eq. 2 (x' = v cos theta, y' = v sin theta, theta' = omega) integrated by classical Runge-Kutta."""
    x, y, th = (float(c) for c in pose)
    h = t / _RK_STEPS

    def f(th_: float) -> tuple[float, float, float]:
        return v * math.cos(th_), v * math.sin(th_), w

    for _ in range(_RK_STEPS):
        k1 = f(th)
        k2 = f(th + 0.5 * h * k1[2])
        k3 = f(th + 0.5 * h * k2[2])
        k4 = f(th + h * k3[2])
        x += h * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0]) / 6
        y += h * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1]) / 6
        th += h * (k1[2] + 2 * k2[2] + 2 * k3[2] + k4[2]) / 6
    return x, y, th


def _ray_distance(ox: float, oy: float, ux: float, uy: float, world: World) -> float:
    """The distance along the unit ray (ox, oy) + s (ux, uy), s >= 0, to the nearest obstacle (inf: none)."""
    best = math.inf
    for ob in world.obstacles:
        if isinstance(ob, Segment):
            ex, ey = ob.bx_m - ob.ax_m, ob.by_m - ob.ay_m
            den = ux * ey - uy * ex
            if den == 0.0:
                continue
            qx, qy = ob.ax_m - ox, ob.ay_m - oy
            s, r = (qx * ey - qy * ex) / den, (qx * uy - qy * ux) / den
            if s >= 0.0 and 0.0 <= r <= 1.0:
                best = min(best, s)
        elif isinstance(ob, Circle):
            qx, qy = ox - ob.x_m, oy - ob.y_m
            b = qx * ux + qy * uy
            disc = b * b - (qx * qx + qy * qy - ob.radius_m**2)
            if disc >= 0.0:
                roots = [s for s in (-b - math.sqrt(disc), -b + math.sqrt(disc)) if s >= 0.0]
                best = min([best, *roots])
    return best


def _expected_readings(pose: Sequence[float], params: Params, world: World) -> list[float]:
    """The ideal ray sonar's readings at ``pose``: each sensor's ray from its mount, range_max without an echo."""
    x, y, th = (float(c) for c in pose)
    c, s = math.cos(th), math.sin(th)
    out = []
    for m in params.sensors.sonars:
        ox, oy = x + c * m.x_m - s * m.y_m, y + s * m.x_m + c * m.y_m
        a = th + m.delta_rad
        d = _ray_distance(ox, oy, math.cos(a), math.sin(a), world)
        out.append(d if d <= params.range_max_m else params.range_max_m)
    return out


def _witness(name: str, ep: Episode, reason: str) -> FuzzWitness:
    return FuzzWitness(
        scenario=name,
        family="harness",
        outcome=ep.outcome,
        time_s=ep.time_s,
        pose=tuple(float(c) for c in ep.final_pose),
        state=ep.states[-1] if ep.states else "",
        obstacles=0,
        min_clearance_m=ep.min_clearance_m,
        reason=reason,
    )


def _verdict(name: str, ep: Episode, failures: list[str], passed: str) -> Outcome:
    if failures:
        return Outcome(Verdict.refuted, _witness(name, ep, failures[0]), f"{len(failures)} disagreement(s); first: {failures[0]}")
    return Outcome(Verdict.not_refuted, message=passed)


def _room(config: Config) -> Episode:
    ctl = Controller(config.variant, config.params, law=config.law, policy_name=config.policy)
    return run_episode(ctl, _ROOM, _ROOM_START, _ROOM_GOAL, SonarModel(), limits=Limits(time_limit_s=20.0))


def _kinematics(config: Config, budget_s: float) -> Outcome:
    ep = _room(config)
    dt = config.params.period_s
    failures = []
    turning = 0
    for k, (v, w) in enumerate(ep.commands[: len(ep.poses) - 2]):
        want = _unicycle(ep.poses[k], float(v), float(w), dt)
        off = math.hypot(want[0] - ep.poses[k + 1][0], want[1] - ep.poses[k + 1][1])
        turning += w != 0.0
        if off > TOL_M or abs(want[2] - ep.poses[k + 1][2]) > TOL_M:
            failures.append(f"tick {k}: pose {list(ep.poses[k + 1])!r}, Eq. 2 gives {list(want)!r} ({off:.3g} m off)")
    assert turning, "the room's episode must turn for the check to test the arc"
    passed = f"{len(ep.poses) - 2} steps ({turning} turning) agree with Eq. 2 within {TOL_M:g} m"
    return _verdict("harness-room", ep, failures, passed)


def _sonar_origin(config: Config, budget_s: float) -> Outcome:
    ep = _room(config)
    failures = []
    for k, row in enumerate(ep.readings):
        want = _expected_readings(ep.poses[k], config.params, _ROOM)
        for i, (got, exp) in enumerate(zip(row, want)):
            if not abs(float(got) - exp) <= TOL_M:
                failures.append(f"tick {k} sensor {i}: reading {float(got)!r}, the ray from its mount gives {exp!r}")
    return _verdict("harness-room", ep, failures, f"{len(ep.readings)} scans agree with rays from the mounts within {TOL_M:g} m")


def _swept_contact(config: Config, budget_s: float) -> Outcome:
    params = config.params
    ctl = Controller(config.variant, params, law=config.law, policy_name=config.policy)
    limits = Limits(time_limit_s=10.0)
    ep = run_episode(ctl, World((_POLE,)), (0.0, 0.0, 0.0), _POLE_GOAL, SonarModel(), limits=limits)
    fp = Footprint.of(params)
    straight = bool(len(ep.commands)) and bool(np.all(ep.commands[:, 1] == 0.0)) and len(set(ep.commands[:, 0])) == 1
    if ep.outcome != "collision" or ep.contact is None or not straight:
        reason = f"outcome {ep.outcome!r}: the pole dead ahead is not reported as hit on a straight drive"
        return _verdict("harness-pole", ep, [reason], "")
    v = float(ep.commands[0, 0])
    # The front edge reaches the pole's nearest point (x = 0.6 - r) at t = (0.6 - r - front) / v.
    front = fp.offset_x_m + fp.half_length_m
    t_touch = (_POLE.x_m - _POLE.radius_m - front - limits.contact_tol_m) / v
    late = ep.contact.time_s - t_touch
    failures = []
    if abs(late) * v > 2.0 * limits.contact_tol_m:
        failures.append(f"contact at t={ep.contact.time_s!r} s, first touch at t={t_touch!r} s ({late * v:.3g} m deep)")
    return _verdict("harness-pole", ep, failures, f"the pole is hit at t={ep.contact.time_s:.6f} s, the instant of first touch")


_CHECKS: dict[str, Callable[[Config, float], Outcome]] = {
    "HARNESS-KINEMATICS": _kinematics,
    "HARNESS-SONAR-ORIGIN": _sonar_origin,
    "HARNESS-SWEPT-CONTACT": _swept_contact,
}


def harness_obligations(selected: Sequence[Selected]) -> list[Obligation]:
    """The harness's self-checks, run with each selected requirement configuration's controller."""
    return [
        Obligation(
            id=name,
            kind="fuzz",
            statement=_STATEMENTS[name],
            role=sel.role,
            variant=sel.config.name,
            check=partial(check, sel.config),
            stage="harness",
        )
        for sel in selected
        if sel.role == "requirement"
        for name, check in _CHECKS.items()
    ]


__all__ = ["TOL_M", "harness_obligations"]
