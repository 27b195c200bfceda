"""Where a collision came from: the touching point and the sonar sector it lies in.

A finding's class includes the sector its obstacle came through, so an accepted collision through
the gap between two beams does not excuse one through another gap or inside a beam. The touching
point is the obstacle's point nearest the footprint at the contact pose: between a convex box and a
segment (a circle's centre, a polygon's edges) the nearest pair has a vertex of one of them, so the
candidates are the segment's end points and the box corners' feet on it. Its sector is read where
the sonars last looked (the pose of the last scan before the contact) off the sensor table and the
beam: inside beam k's wedge (``beam k``), between two neighbouring wedges (``gap i-j``, the gaps
SENSE-BLIND-* derives), or in none of them (``outside``: beside or behind the array's outermost
beams).
"""

from __future__ import annotations

import math

from nav_impl.sim.collision import Footprint
from nav_impl.sim.episode import Episode
from nav_impl.sim.kinematics import Pose
from nav_impl.sim.world import Circle, Obstacle, Polygon, Segment
from spec.params import Params

_CORNERS = ((-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0))


def _box_frame(fp: Footprint, pose: Pose, x: float, y: float) -> tuple[float, float]:
    c, s = math.cos(pose[2]), math.sin(pose[2])
    dx, dy = x - pose[0], y - pose[1]
    return c * dx + s * dy - fp.offset_x_m, c * dy - s * dx


def _to_box(fp: Footprint, bx: float, by: float) -> float:
    return math.hypot(max(abs(bx) - fp.half_length_m, 0.0), max(abs(by) - fp.half_width_m, 0.0))


def _nearest_on_segment(fp: Footprint, a: tuple[float, float], b: tuple[float, float]) -> tuple[float, float]:
    """Box-frame point of segment a-b nearest the box."""
    ex, ey = b[0] - a[0], b[1] - a[1]
    ee = ex * ex + ey * ey
    candidates = [a, b]
    for sx, sy in _CORNERS:
        cx, cy = sx * fp.half_length_m, sy * fp.half_width_m
        t = min(max(((cx - a[0]) * ex + (cy - a[1]) * ey) / ee, 0.0), 1.0) if ee > 0.0 else 0.0
        candidates.append((a[0] + t * ex, a[1] + t * ey))
    return min(candidates, key=lambda p: _to_box(fp, *p))


def touching_point(obstacle: Obstacle, fp: Footprint, pose: Pose) -> tuple[float, float]:
    """Body-frame point (origin at the body origin, x forward) of ``obstacle`` nearest the
    footprint at ``pose``."""
    if isinstance(obstacle, Circle):
        qx, qy = _box_frame(fp, pose, obstacle.x_m, obstacle.y_m)
        nx = min(max(qx, -fp.half_length_m), fp.half_length_m)
        ny = min(max(qy, -fp.half_width_m), fp.half_width_m)
        gap = math.hypot(qx - nx, qy - ny)
        # The circle's point on the line from its centre to the box's nearest point (the centre
        # itself when it lies inside the box).
        k = min(obstacle.radius_m / gap, 1.0) if gap > 0.0 else 0.0
        px, py = qx + k * (nx - qx), qy + k * (ny - qy)
    else:
        if isinstance(obstacle, Segment):
            edges = [(obstacle.ax_m, obstacle.ay_m, obstacle.bx_m, obstacle.by_m)]
        elif isinstance(obstacle, Polygon):
            edges = obstacle.edges()
        else:  # pragma: no cover - Obstacle is a closed union
            raise TypeError(f"obstacle={obstacle!r}: not an obstacle")
        points = [_nearest_on_segment(fp, _box_frame(fp, pose, ax, ay), _box_frame(fp, pose, bx, by)) for ax, ay, bx, by in edges]
        px, py = min(points, key=lambda p: _to_box(fp, *p))
    return px + fp.offset_x_m, py


def _angle_from(p: tuple[float, float], x: float, y: float, axis: float) -> float:
    """Angle of point p seen from (x, y), relative to ``axis``, in (-pi, pi]."""
    a = math.atan2(p[1] - y, p[0] - x) - axis
    return math.atan2(math.sin(a), math.cos(a))


def sector(point: tuple[float, float], params: Params, aperture_rad: float) -> str:
    """The sonar sector of body-frame ``point``: ``beam k``, ``gap i-j`` or ``outside``."""
    sonars = params.sensors.sonars
    half = aperture_rad / 2
    seen = [_angle_from(point, s.x_m, s.y_m, s.delta_rad) for s in sonars]
    for k, a in enumerate(seen):
        if abs(a) <= half:
            return f"beam {k}"
    # Neighbours in bearing order, left to right: the gap between beam i and the next beam j to
    # its right lies clockwise of i's right edge and counter-clockwise of j's left edge.
    order = sorted(range(len(sonars)), key=lambda k: sonars[k].delta_rad, reverse=True)
    for i, j in zip(order, order[1:]):
        if seen[i] < -half and seen[j] > half:
            lo, hi = sorted((i, j))
            return f"gap {lo}-{hi}"
    return "outside"


def scanned_point(point: tuple[float, float], pose: Pose, scanned: Pose) -> tuple[float, float]:
    """Body-frame ``point`` at ``pose``, in the body frame of ``scanned``."""
    c, s = math.cos(pose[2]), math.sin(pose[2])
    wx, wy = pose[0] + c * point[0] - s * point[1], pose[1] + s * point[0] + c * point[1]
    c, s = math.cos(scanned[2]), math.sin(scanned[2])
    dx, dy = wx - scanned[0], wy - scanned[1]
    return c * dx + s * dy, c * dy - s * dx


def contact_sector(obstacle: Obstacle, fp: Footprint, episode: Episode, params: Params, aperture_rad: float) -> str:
    """The sector a collision of ``episode`` with ``obstacle`` came through: its touching point at
    contact, where the sonars saw it at their last scan before the contact. Read at the contact pose
    instead, a pole that was in a gap at every scan reads as inside the beam it reaches only in the
    last control period, which no scan saw."""
    assert episode.contact is not None and len(episode.poses) >= 2, "a collision after at least one scan"
    contact = episode.contact.pose
    scanned = tuple(float(v) for v in episode.poses[-2])
    point = scanned_point(touching_point(obstacle, fp, contact), contact, (scanned[0], scanned[1], scanned[2]))
    return sector(point, params, aperture_rad)


__all__ = ["contact_sector", "scanned_point", "sector", "touching_point"]
