"""The obstacle world: circles, segments and polygons, packed into numpy arrays for ray casting.

Obstacles are static and taller than the sonar ring (0.215 m), so every one of them echoes.
A polygon is a solid: its edges echo and its interior counts as occupied.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import ArrayLike, NDArray

from spec.errors import InputError
from spec.ranges import WORLD, checked

Array = NDArray[np.float64]


def _coordinate(name: str, value: object) -> float:
    """A world coordinate as a float, in ``spec.ranges.WORLD``'s range."""
    return checked(name, value, *WORLD["coordinate_m"], error=InputError)


@dataclass(frozen=True)
class Circle:
    """A round obstacle (a pole, a bin, a table leg)."""

    x_m: float
    y_m: float
    radius_m: float

    def __post_init__(self) -> None:
        for n in ("x_m", "y_m"):
            object.__setattr__(self, n, _coordinate(n, getattr(self, n)))
        object.__setattr__(self, "radius_m", checked("radius_m", self.radius_m, *WORLD["radius_m"], error=InputError))


@dataclass(frozen=True)
class Segment:
    """A thin wall from (ax, ay) to (bx, by)."""

    ax_m: float
    ay_m: float
    bx_m: float
    by_m: float

    def __post_init__(self) -> None:
        for n in ("ax_m", "ay_m", "bx_m", "by_m"):
            object.__setattr__(self, n, _coordinate(n, getattr(self, n)))
        length = math.hypot(self.bx_m - self.ax_m, self.by_m - self.ay_m)
        if length < WORLD["length_m"][0]:
            raise InputError(
                f"b={[self.bx_m, self.by_m]!r}: a segment needs two end points at least {WORLD['length_m'][0]} m apart"
            )


@dataclass(frozen=True)
class Polygon:
    """A solid simple polygon given by its vertices in order (a box, a cabinet).

    A last vertex equal to the first (a closed ring, as GeoJSON writes it) is dropped; any other
    defect (a repeated vertex, an edge shorter than ``WORLD["length_m"]``, a spike folding back on
    itself, crossing or touching edges, zero area) raises InputError naming the vertex: the
    queries divide by edge lengths and count boundary crossings, so none of these can be cleaned
    without guessing what the author meant.
    """

    vertices_m: tuple[tuple[float, float], ...]

    def __post_init__(self) -> None:
        raw = list(self.vertices_m)
        if len(raw) > 1 and raw[-1] == raw[0]:
            raw = raw[:-1]
        lo, hi = WORLD["vertices"]
        if not lo <= len(raw) <= hi:
            raise InputError(f"vertices={len(raw)!r}: expected {int(lo)} to {int(hi)} distinct vertices")
        vs = tuple((_coordinate(f"vertices[{i}][0]", x), _coordinate(f"vertices[{i}][1]", y)) for i, (x, y) in enumerate(raw))
        _check_simple(vs)
        object.__setattr__(self, "vertices_m", vs)

    def edges(self) -> list[tuple[float, float, float, float]]:
        """Closed boundary as (ax, ay, bx, by) rows."""
        vs = self.vertices_m
        return [(*vs[i], *vs[(i + 1) % len(vs)]) for i in range(len(vs))]


def _check_simple(vs: tuple[tuple[float, float], ...]) -> None:
    """Raise InputError unless ``vs`` bounds a simple polygon of positive area (see Polygon)."""
    seen: dict[tuple[float, float], int] = {}
    for i, v in enumerate(vs):
        if v in seen:
            raise InputError(f"vertices[{i}]={list(v)!r}: repeats vertices[{seen[v]}]")
        seen[v] = i
    a = np.array(vs)
    e = np.roll(a, -1, axis=0) - a  # e[i] runs from vertex i to vertex i + 1
    n = len(vs)
    short = np.flatnonzero(np.hypot(e[:, 0], e[:, 1]) < WORLD["length_m"][0])
    if short.size:
        i = int(short[0])
        raise InputError(
            f"vertices[{(i + 1) % n}]={list(vs[(i + 1) % n])!r}: closer than {WORLD['length_m'][0]} m to vertices[{i}]"
        )
    nxt = np.roll(e, -1, axis=0)
    fold = np.flatnonzero((e[:, 0] * nxt[:, 1] - e[:, 1] * nxt[:, 0] == 0.0) & ((e * nxt).sum(axis=1) < 0.0))
    if fold.size:
        i = (int(fold[0]) + 1) % n
        raise InputError(f"vertices[{i}]={list(vs[i])!r}: the boundary folds back on itself here")
    for i in range(n - 2):
        j = np.arange(i + 2, n if i > 0 else n - 1)  # the edges not adjacent to edge i
        if j.size and _edges_meet(a[i], e[i], a[j], e[j]).any():
            k = int(j[_edges_meet(a[i], e[i], a[j], e[j])][0])
            raise InputError(f"vertices[{k}]={list(vs[k])!r}: edge {k} crosses or touches edge {i} (not a simple polygon)")
    area = 0.5 * abs(float(np.sum(a[:, 0] * np.roll(a[:, 1], -1) - np.roll(a[:, 0], -1) * a[:, 1])))
    if area < WORLD["area_m2"][0]:
        raise InputError(f"vertices={[list(v) for v in vs]!r}: area {area!r} m^2 is below {WORLD['area_m2'][0]}")


def _edges_meet(p: Array, r: Array, q: Array, s: Array) -> NDArray[np.bool_]:
    """Whether the closed segment p + t r meets each closed segment q[k] + u s[k]."""

    def side(o: Array, d: Array, x: Array) -> Array:
        return np.sign(d[..., 0] * (x[..., 1] - o[..., 1]) - d[..., 1] * (x[..., 0] - o[..., 0]))

    d1, d2 = side(p, r, q), side(p, r, q + s)
    d3, d4 = side(q, s, p), side(q, s, p + r)
    cross = (d1 * d2 <= 0) & (d3 * d4 <= 0)
    # Collinear edges meet only when their extents overlap.
    collinear = (d1 == 0) & (d2 == 0)
    lo_p, hi_p = np.minimum(p, p + r), np.maximum(p, p + r)
    lo_q, hi_q = np.minimum(q, q + s), np.maximum(q, q + s)
    overlap = np.all((lo_q <= hi_p) & (lo_p <= hi_q), axis=-1)
    return np.asarray(np.where(collinear, overlap, cross))


Obstacle = Circle | Segment | Polygon


def box(cx: float, cy: float, half_x: float, half_y: float, angle_rad: float = 0.0) -> Polygon:
    """A rectangle centred at (cx, cy), rotated by angle_rad."""
    c, s = math.cos(angle_rad), math.sin(angle_rad)
    corners = [(-half_x, -half_y), (half_x, -half_y), (half_x, half_y), (-half_x, half_y)]
    return Polygon(tuple((cx + c * x - s * y, cy + s * x + c * y) for x, y in corners))


@dataclass(frozen=True)
class RayHits:
    """Nearest echo along each ray: distance (inf when nothing within range), |cos| of the
    angle between ray and surface normal, and the index of the obstacle hit (-1 for none)."""

    distance_m: Array
    cos_incidence: Array
    obstacle: NDArray[np.int64]


@dataclass(frozen=True)
class World:
    """A set of static obstacles; the packed arrays are built once and shared by every query."""

    obstacles: tuple[Obstacle, ...] = ()

    @cached_property
    def segments(self) -> Array:
        """Every wall and polygon edge as rows (ax, ay, bx, by)."""
        rows: list[tuple[float, float, float, float]] = []
        for ob in self.obstacles:
            if isinstance(ob, Segment):
                rows.append((ob.ax_m, ob.ay_m, ob.bx_m, ob.by_m))
            elif isinstance(ob, Polygon):
                rows.extend(ob.edges())
        return np.array(rows, dtype=float).reshape(-1, 4)

    @cached_property
    def segment_owner(self) -> NDArray[np.int64]:
        """Obstacle index of each row of ``segments``."""
        own: list[int] = []
        for i, ob in enumerate(self.obstacles):
            if isinstance(ob, Segment):
                own.append(i)
            elif isinstance(ob, Polygon):
                own.extend([i] * len(ob.vertices_m))
        return np.array(own, dtype=np.int64)

    @cached_property
    def polygon_edges(self) -> NDArray[np.bool_]:
        """Which rows of ``segments`` bound a solid polygon (for inside tests)."""
        return np.array([isinstance(self.obstacles[i], Polygon) for i in self.segment_owner], dtype=bool)

    @cached_property
    def circles(self) -> Array:
        """Every circle as rows (x, y, r)."""
        rows = [(ob.x_m, ob.y_m, ob.radius_m) for ob in self.obstacles if isinstance(ob, Circle)]
        return np.array(rows, dtype=float).reshape(-1, 3)

    @cached_property
    def circle_owner(self) -> NDArray[np.int64]:
        """Obstacle index of each row of ``circles``."""
        return np.array([i for i, ob in enumerate(self.obstacles) if isinstance(ob, Circle)], dtype=np.int64)

    def bounds(self) -> tuple[float, float, float, float]:
        """(xmin, ymin, xmax, ymax) of every obstacle, or zeros for an empty world."""
        xs = [
            *self.segments[:, 0],
            *self.segments[:, 2],
            *(self.circles[:, 0] - self.circles[:, 2]),
            *(self.circles[:, 0] + self.circles[:, 2]),
        ]
        ys = [
            *self.segments[:, 1],
            *self.segments[:, 3],
            *(self.circles[:, 1] - self.circles[:, 2]),
            *(self.circles[:, 1] + self.circles[:, 2]),
        ]
        return (min(xs), min(ys), max(xs), max(ys)) if xs else (0.0, 0.0, 0.0, 0.0)

    @cached_property
    def segment_columns(self) -> tuple[Array, Array, Array, Array, Array]:
        """(ax, ay, ex, ey, 1/|e|) of every segment row, e = b - a: what the queries read."""
        seg = self.segments
        ex, ey = seg[:, 2] - seg[:, 0], seg[:, 3] - seg[:, 1]
        return seg[:, 0].copy(), seg[:, 1].copy(), ex, ey, 1.0 / np.hypot(ex, ey)

    def ray_cast(self, origins: Array, directions: Array) -> RayHits:
        """Nearest intersection of rays (origins[K, 2], unit directions[K, 2]) with every obstacle.

        A ray starting inside a circle or on a surface reads 0. Rays parallel to a wall do not see it
        (a wall seen edge-on has no area to echo from).
        """
        k = origins.shape[0]
        rows = np.arange(k)
        best = np.full(k, np.inf)
        cos_inc = np.ones(k)
        owner = np.full(k, -1, dtype=np.int64)
        ox, oy = origins[:, 0:1], origins[:, 1:2]
        ux, uy = directions[:, 0:1], directions[:, 1:2]
        # Misses produce inf and NaN on the way (parallel walls, circles not met); every comparison
        # below is written so that NaN counts as a miss.
        with np.errstate(divide="ignore", invalid="ignore"):
            if self.segments.shape[0]:
                ax, ay, ex, ey, inv_len = self.segment_columns
                denom = ux * ey - uy * ex  # cross(u, e)  [K, M]
                wx, wy = ax - ox, ay - oy  # a - o        [K, M]
                t = (wx * ey - wy * ex) / denom  # along the ray
                s = (wx * uy - wy * ux) / denom  # along the wall, in [0, 1]
                t[~((t >= 0.0) & (s >= 0.0) & (s <= 1.0))] = np.inf
                j = np.argmin(t, axis=1)
                best = t[rows, j]
                # |cos| between ray and wall normal = |cross(u, e)| / |e|
                cos_inc = np.where(np.isfinite(best), np.abs(denom[rows, j]) * inv_len[j], 1.0)
                owner = np.where(np.isfinite(best), self.segment_owner[j], -1)
            cir = self.circles
            if cir.shape[0]:
                qx, qy = ox - cir[:, 0], oy - cir[:, 1]  # o - c  [K, C]
                b = ux * qx + uy * qy
                cc = qx * qx + qy * qy - cir[:, 2] * cir[:, 2]
                t = -b - np.sqrt(b * b - cc)
                t[cc <= 0.0] = 0.0
                t[~(t >= 0.0)] = np.inf
                j = np.argmin(t, axis=1)
                tj = t[rows, j]
                hit = tj < best
                if hit.any():
                    # normal at the hit point is (o + t u - c) / r; |cos| = |u . n|
                    nx = qx[rows, j] + tj * ux[:, 0]
                    ny = qy[rows, j] + tj * uy[:, 0]
                    c = np.where(tj > 0.0, np.abs(ux[:, 0] * nx + uy[:, 0] * ny) / cir[j, 2], 1.0)
                    best = np.where(hit, tj, best)
                    cos_inc = np.where(hit, c, cos_inc)
                    owner = np.where(hit, self.circle_owner[j], owner)
        return RayHits(distance_m=best, cos_incidence=np.minimum(cos_inc, 1.0), obstacle=owner)

    def sector_cast(self, origins: Array, axes: Array, half_angle_rad: float) -> tuple[Array, Array]:
        """Echo candidates in the circular sectors (apex origins[K, 2], unit axes[K, 2], half-angle
        below pi/2): distances [K, J] and |cos| of the incidence [K, J] (inf where none).

        The nearest point of an obstacle inside a sector is exact, not sampled: for a circle it is
        on the line to its centre when that bearing is inside the sector; for a segment it is its
        closest point when inside, else an end point inside; otherwise the nearest point lies on
        one of the sector's two boundary rays. Those points face the apex (a closest point, a
        corner), so they echo at normal incidence; boundary-ray hits carry their own incidence.
        """
        cos_a, sin_a = math.cos(half_angle_rad), math.sin(half_angle_rad)
        ox, oy = origins[:, 0:1], origins[:, 1:2]
        ux, uy = axes[:, 0:1], axes[:, 1:2]

        def inside(px: Array, py: Array) -> tuple[Array, NDArray[np.bool_]]:
            dx, dy = px - ox, py - oy
            n = np.hypot(dx, dy)
            return n, (dx * ux + dy * uy) >= n * cos_a

        dists = []
        cir = self.circles
        if cir.shape[0]:
            n, ok = inside(cir[:, 0], cir[:, 1])
            dists.append(np.where(ok, np.maximum(n - cir[:, 2], 0.0), np.inf))
        seg = self.segments
        if seg.shape[0]:
            ax, ay, ex, ey, inv_len = self.segment_columns
            t = np.clip(((ox - ax) * ex + (oy - ay) * ey) * (inv_len * inv_len), 0.0, 1.0)
            for px, py in ((ax + t * ex, ay + t * ey), (ax, ay), (seg[:, 2], seg[:, 3])):
                n, ok = inside(px, py)
                dists.append(np.where(ok, n, np.inf))
        # both boundary rays of every sector (the axis turned by -half_angle, then +half_angle), in one cast
        k = origins.shape[0]
        edges = np.concatenate(
            [
                np.concatenate([ux * cos_a + uy * sin_a, uy * cos_a - ux * sin_a], axis=1),
                np.concatenate([ux * cos_a - uy * sin_a, uy * cos_a + ux * sin_a], axis=1),
            ]
        )
        hits = self.ray_cast(np.concatenate([origins, origins]), edges)
        dists.append(hits.distance_m.reshape(2, k).T)
        d = np.concatenate(dists, axis=1)
        c = np.concatenate([np.ones((k, d.shape[1] - 2)), hits.cos_incidence.reshape(2, k).T], axis=1)
        return d, c

    def _odd_crossings(self, px: Array, py: Array) -> tuple[NDArray[np.bool_], NDArray[np.int64]]:
        """For each point and polygon, whether a ray to +x crosses its boundary an odd number
        of times (the crossing-number test), with the polygons' obstacle indices."""
        mask = self.polygon_edges
        seg, own = self.segments[mask], self.segment_owner[mask]
        ax, ay, bx, by = seg[:, 0], seg[:, 1], seg[:, 2], seg[:, 3]
        x, y = px[..., None], py[..., None]
        straddles = (ay > y) != (by > y)
        with np.errstate(divide="ignore", invalid="ignore"):
            xc = ax + (y - ay) * (bx - ax) / (by - ay)
        cross = straddles & (x < xc)
        polys = np.unique(own)
        odd = np.stack([(np.count_nonzero(cross[..., own == o], axis=-1) % 2) == 1 for o in polys], axis=-1)
        return odd, polys

    def inside_polygon(self, px: Array, py: Array) -> NDArray[np.bool_]:
        """Whether each point lies inside some solid polygon."""
        px, py = np.asarray(px, dtype=float), np.asarray(py, dtype=float)
        if not self.polygon_edges.any():
            return np.zeros(px.shape, dtype=bool)
        return np.asarray(self._odd_crossings(px, py)[0].any(axis=-1))

    def polygon_at(self, x: float, y: float) -> int:
        """Index of a solid polygon containing the point, or -1."""
        if not self.polygon_edges.any():
            return -1
        odd, polys = self._odd_crossings(np.array(x, dtype=float), np.array(y, dtype=float))
        hits = polys[odd]
        return int(hits[0]) if hits.size else -1

    def distance_to_points(self, px: ArrayLike, py: ArrayLike) -> Array:
        """Distance from each point to the nearest obstacle surface; 0 inside an obstacle."""
        px, py = np.asarray(px, dtype=float), np.asarray(py, dtype=float)
        out = np.full(px.shape, np.inf)
        x, y = px[..., None], py[..., None]
        seg = self.segments
        if seg.shape[0]:
            ax, ay = seg[:, 0], seg[:, 1]
            ex, ey = seg[:, 2] - ax, seg[:, 3] - ay
            s = np.clip(((x - ax) * ex + (y - ay) * ey) / (ex * ex + ey * ey), 0.0, 1.0)
            out = np.minimum(out, np.min(np.hypot(x - ax - s * ex, y - ay - s * ey), axis=-1))
        cir = self.circles
        if cir.shape[0]:
            d = np.hypot(x - cir[:, 0], y - cir[:, 1]) - cir[:, 2]
            out = np.minimum(out, np.maximum(np.min(d, axis=-1), 0.0))
        return np.where(self.inside_polygon(px, py), 0.0, out)
