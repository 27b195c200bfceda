"""The checker of Section 4's constraints (spec.paper): which of them a world, or a run, satisfies.

Every constraint of ``spec.paper.CONSTRAINTS`` gets one typed ``ConstraintCheck``: it holds, fails,
or is not applicable (a run constraint asked of a world, or the reverse), with the measured value
and the bound it was held to.
"""

from __future__ import annotations

import math

import numpy as np

from nav_impl.sim.collision import Footprint, clearance
from nav_impl.sim.episode import Episode
from nav_impl.sim.kinematics import wrap
from nav_impl.sim.scenario import Scenario
from nav_impl.sim.world import World
from proofs.paper.route import Grid, Route
from proofs.records import ConstraintCheck, ConstraintStatus
from spec import paper
from spec.derived import zone_m
from spec.params import Params

_HOLDS, _FAILS, _NA = ConstraintStatus.holds, ConstraintStatus.fails, ConstraintStatus.not_applicable


def _result(cid: str, ok: bool | None, measured: float | None, bound: float | None, note: str = "") -> ConstraintCheck:
    c = paper.BY_ID[cid]
    status = _NA if ok is None else (_HOLDS if ok else _FAILS)
    return ConstraintCheck(cid, c.applies_to, c.basis, status, measured, bound, note, tuple(s.line for s in c.sources))


def _segment_distance(world: World, a: tuple[float, float], b: tuple[float, float], samples: int = 61) -> float:
    t = np.linspace(0.0, 1.0, samples)
    return (
        float(np.min(world.distance_to_points(a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]))))
        if world.obstacles
        else math.inf
    )


def _bearing_cover(world: World, centre: tuple[float, float], radius_m: float, bearings: int = 72) -> float:
    """The fraction of bearings from ``centre`` along which an obstacle lies within ``radius_m``."""
    if not world.obstacles:
        return 0.0
    ang = np.linspace(0.0, 2 * math.pi, bearings, endpoint=False)
    hits = world.ray_cast(np.tile(np.array(centre, dtype=float), (bearings, 1)), np.column_stack([np.cos(ang), np.sin(ang)]))
    return float(np.mean(hits.distance_m <= radius_m))


def check_world(scenario: Scenario, params: Params, grid: Grid | None = None) -> tuple[ConstraintCheck, ...]:
    """Every constraint for the world of ``scenario`` (run constraints are not applicable);
    ``params`` gives R, D_s, d-bar_min and the footprint (the paper's, Section 4.1)."""
    world, start, goal = scenario.world, scenario.start, scenario.goal
    grid = grid or Grid(world, (start[0], start[1]), goal)
    fp = Footprint.of(params)
    r, zone = params.robot_radius_m, zone_m(params)
    out: list[ConstraintCheck] = []
    d_start = math.dist(start[:2], paper.START_POSE[:2]) + abs(wrap(start[2] - paper.START_POSE[2]))
    out.append(_result("PAPER-START", d_start <= 1e-9, d_start, 0.0, "distance of the start pose from (0, 0, 0)"))
    d_goal = math.dist(goal, paper.TARGET)
    out.append(_result("PAPER-TARGET", d_goal <= 1e-9, d_goal, 0.0, "distance of the goal from (5.5, 3.5)"))
    c_final, _ = clearance(world, fp, paper.FINAL_POSE)
    out.append(_result("PAPER-FINAL-POSE-FREE", c_final > 0.0, c_final, 0.0, "footprint clearance at the final pose (m)"))
    b = (start[0] + paper.AB_LENGTH_M * math.cos(start[2]), start[1] + paper.AB_LENGTH_M * math.sin(start[2]))
    d_ab = _segment_distance(world, (start[0], start[1]), b)
    out.append(
        _result("PAPER-ZONE-AB-FREE", d_ab >= paper.AB_CLEAR_M, d_ab, paper.AB_CLEAR_M, "nearest obstacle to the first leg (m)")
    )
    fastest, shortest = grid.fastest(r, params.dmin_bar_m), grid.shortest(r)
    out.append(_dense(world, (start[0], start[1]), b, goal, shortest))
    narrow, wide = grid.connected(zone), grid.connected(r)
    note = f"a route {zone:g} m clear: {'yes' if narrow else 'no'}; {r:g} m clear: {'yes' if wide else 'no'}"
    out.append(_result("PAPER-ZONE-CD-PASSAGE", (not narrow) and wide, None, None, note))
    cover = _bearing_cover(world, goal, paper.DE_RING_M)
    out.append(
        _result(
            "PAPER-ZONE-DE-SURROUNDED", cover >= paper.DE_MIN_COVER, cover, paper.DE_MIN_COVER, "fraction of bearings blocked"
        )
    )
    fx, fy, fth = paper.FINAL_POSE
    steps = np.linspace(0.0, paper.APPROACH_M, 13)
    c_app = min(clearance(world, fp, (fx - s * math.cos(fth), fy - s * math.sin(fth), fth))[0] for s in steps)
    out.append(_result("PAPER-APPROACH-FORWARD", c_app > 0.0, c_app, 0.0, "least footprint clearance on the final leg (m)"))
    readings = [v for v in paper.V_MAX_READINGS if v.paper]
    if shortest is None:
        out.append(_result("PAPER-MEAN-SPEED", False, None, None, f"no route {r:g} m clear"))
    else:
        mean = paper.implied_mean_speed_mps(shortest.length_m)
        slowest = min(v.v_max_mps for v in readings)
        times = ", ".join(f"{shortest.time_s(v.v_max_mps):.1f} s at {v.v_max_mps:g} m/s" for v in paper.V_MAX_READINGS)
        note = f"shortest grid route {shortest.length_m:.2f} m; at v_max it takes {times}"
        out.append(_result("PAPER-MEAN-SPEED", mean <= slowest, mean, slowest, note))
    if fastest is None:
        out.append(_result("PAPER-TIME-IDEAL", False, None, paper.TIME_S, f"no route {r:g} m clear"))
    else:
        worst = max(fastest.time_s(v.v_max_mps) for v in readings)
        times = ", ".join(f"{fastest.time_s(v.v_max_mps):.1f} s at {v.v_max_mps:g} m/s" for v in paper.V_MAX_READINGS)
        out.append(_result("PAPER-TIME-IDEAL", worst <= paper.TIME_S, worst, paper.TIME_S, f"fastest grid route: {times}"))
    out += [_result(c.id, None, None, None, "a run constraint") for c in paper.CONSTRAINTS if c.applies_to == "run"]
    return tuple(out)


def _dense(
    world: World, a: tuple[float, float], b: tuple[float, float], goal: tuple[float, float], route: Route | None
) -> ConstraintCheck:
    """B-C: obstacles near the shortest route, away from the first leg and the target's ring."""
    if route is None:
        return _result("PAPER-ZONE-BC-DENSE", False, None, float(paper.BC_MIN_OBSTACLES), "no route to measure along")
    pts = np.array(route.points_m)
    ab = np.array(b) - np.array(a)
    t = np.clip(((pts - np.array(a)) @ ab) / float(ab @ ab), 0.0, 1.0) if float(ab @ ab) > 0 else np.zeros(len(pts))
    off_ab = np.hypot(*(pts - (np.array(a) + t[:, None] * ab)).T) > paper.AB_CLEAR_M
    off_ring = np.hypot(pts[:, 0] - goal[0], pts[:, 1] - goal[1]) > paper.DE_RING_M
    mid = pts[off_ab & off_ring]
    count = 0
    for ob in world.obstacles:
        if mid.size and float(np.min(World((ob,)).distance_to_points(mid[:, 0], mid[:, 1]))) <= paper.BC_ROUTE_M:
            count += 1
    ok = count >= paper.BC_MIN_OBSTACLES
    return _result(
        "PAPER-ZONE-BC-DENSE", ok, float(count), float(paper.BC_MIN_OBSTACLES), "obstacles near the middle of the shortest route"
    )


def check_run(episode: Episode, params: Params) -> tuple[ConstraintCheck, ...]:
    """Every constraint for a run (world constraints are not applicable)."""
    out = [_result(c.id, None, None, None, "a world constraint") for c in paper.CONSTRAINTS if c.applies_to == "world"]
    reached = episode.outcome == "reached"
    out.append(_result("RUN-REACHED", reached, None, None, f"{episode.outcome}: {episode.reason}"))
    err = abs(episode.time_s - paper.TIME_S) / paper.TIME_S
    out.append(_result("RUN-TIME", err <= paper.RUN_TIME_TOL if reached else False, episode.time_s, paper.TIME_S, "time (s)"))
    x, y, th = episode.final_pose
    fx, fy, fth = paper.FINAL_POSE
    d, dth = math.hypot(x - fx, y - fy), abs(wrap(th - fth))
    ok = d <= paper.RUN_POSE_TOL_M and dth <= paper.RUN_HEADING_TOL_RAD
    out.append(_result("RUN-FINAL-POSE", ok, d, paper.RUN_POSE_TOL_M, f"heading off by {dth:.3f} rad"))
    v, w = (episode.commands[:, 0], episode.commands[:, 1]) if episode.ticks else (np.zeros(0), np.zeros(0))
    least = float(v.min()) if v.size else 0.0
    out.append(_result("RUN-FORWARD-ONLY", least >= 0.0, least, 0.0, "least commanded v (m/s)"))
    over = max(float(np.abs(v).max(initial=0.0)) / params.v_max_mps, float(np.abs(w).max(initial=0.0)) / params.omega_max_radps)
    out.append(_result("RUN-SPEED-BOUND", over <= 1.0 + 1e-12, over, 1.0, "largest |v|/v_max or |omega|/omega_max"))
    steps = np.diff(episode.poses[:, :2], axis=0)
    length = float(np.hypot(steps[:, 0], steps[:, 1]).sum()) if len(steps) else 0.0
    mean = length / episode.time_s if episode.time_s > 0 else 0.0
    out.append(
        _result("RUN-MEAN-SPEED", mean >= paper.STRAIGHT_MEAN_SPEED_MPS, mean, paper.STRAIGHT_MEAN_SPEED_MPS, "mean speed (m/s)")
    )
    return tuple(out)


def holds(checks: tuple[ConstraintCheck, ...]) -> bool:
    """Whether no applicable constraint fails (an ``estimate`` is reported, never required)."""
    return all(c.status is not _FAILS for c in checks if c.basis != "estimate")
