"""Routes through a world on a grid: which clearances connect start and target, the shortest
route and the fastest route under the paper's speed law (Eq. 15-16: v <= mu v_max).

The grid is an approximation, stated wherever its numbers are shown: cells of ``CELL_M``, a cell is
open at clearance t when its centre is at least t from every obstacle, moves go to the 16 nearest
cells (so a route is at most about 3 % longer than the continuous one), and the speed factor of a
move is taken at the clearance of its two ends.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from scipy import ndimage
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import dijkstra

from nav_impl.sim.world import World

CELL_M = 0.05
PAD_M = 1.0
#: The 16 moves: the 8 neighbours and the 8 knight moves.
_MOVES = ((1, 0), (0, 1), (1, 1), (1, -1), (2, 1), (1, 2), (2, -1), (1, -2))


@dataclass(frozen=True)
class Route:
    """A route found on the grid: its points, length and cost (seconds at v_max = 1 m/s)."""

    points_m: tuple[tuple[float, float], ...]
    length_m: float
    unit_time_s: float  # time at v_max = 1 m/s: divide by v_max for the time at that speed

    def time_s(self, v_max_mps: float) -> float:
        """The route's time at ``v_max_mps``."""
        return self.unit_time_s / v_max_mps


class Grid:
    """The clearance of every cell of a world's bounding box (with start and target inside)."""

    def __init__(self, world: World, start: tuple[float, float], target: tuple[float, float], cell_m: float = CELL_M) -> None:
        x0, y0, x1, y1 = world.bounds()
        xs = (x0, x1, start[0], target[0]) if world.obstacles else (start[0], target[0])
        ys = (y0, y1, start[1], target[1]) if world.obstacles else (start[1], target[1])
        self.cell_m = cell_m
        self.x0, self.y0 = min(xs) - PAD_M, min(ys) - PAD_M
        self.nx = int(math.ceil((max(xs) + PAD_M - self.x0) / cell_m)) + 1
        self.ny = int(math.ceil((max(ys) + PAD_M - self.y0) / cell_m)) + 1
        gx, gy = np.meshgrid(self.x0 + cell_m * np.arange(self.nx), self.y0 + cell_m * np.arange(self.ny), indexing="ij")
        self.clearance_m = world.distance_to_points(gx, gy) if world.obstacles else np.full(gx.shape, np.inf)
        self.start = self.cell(start)
        self.target = self.cell(target)

    def cell(self, p: tuple[float, float]) -> tuple[int, int]:
        """The cell whose centre is nearest ``p``."""
        i = int(round((p[0] - self.x0) / self.cell_m))
        j = int(round((p[1] - self.y0) / self.cell_m))
        return min(max(i, 0), self.nx - 1), min(max(j, 0), self.ny - 1)

    def centre(self, i: int, j: int) -> tuple[float, float]:
        """The centre of cell (i, j)."""
        return self.x0 + self.cell_m * i, self.y0 + self.cell_m * j

    def connected(self, clearance_m: float) -> bool:
        """Whether start and target are joined by side-adjacent cells all ``clearance_m`` clear."""
        open_ = self.clearance_m >= clearance_m
        if not (open_[self.start] and open_[self.target]):
            return False
        labels, _ = ndimage.label(open_)
        return bool(labels[self.start] == labels[self.target])

    @cached_property
    def _edges(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(from, to, length, mean clearance) of every move between two cells, both directions."""
        idx = np.arange(self.nx * self.ny).reshape(self.nx, self.ny)
        a, b, length, clear = [], [], [], []
        for di, dj in _MOVES:
            i0, i1 = max(0, -di), self.nx - max(0, di)
            j0, j1 = max(0, -dj), self.ny - max(0, dj)
            src = idx[i0:i1, j0:j1].ravel()
            dst = idx[i0 + di : i1 + di, j0 + dj : j1 + dj].ravel()
            c = np.minimum(self.clearance_m[i0:i1, j0:j1], self.clearance_m[i0 + di : i1 + di, j0 + dj : j1 + dj]).ravel()
            n = src.size
            a += [src, dst]
            b += [dst, src]
            length += [np.full(2 * n, self.cell_m * math.hypot(di, dj))]
            clear += [c, c]
        return np.concatenate(a), np.concatenate(b), np.concatenate(length), np.concatenate(clear)

    def _route(self, clearance_m: float, speed_law: bool, dmin_bar_m: float) -> Route | None:
        a, b, length, clear = self._edges
        keep = clear >= clearance_m
        mu = np.minimum(1.0, clear[keep] / dmin_bar_m) if speed_law else np.ones(int(keep.sum()))
        cost = length[keep] / mu
        n = self.nx * self.ny
        graph = coo_matrix((cost, (a[keep], b[keep])), shape=(n, n)).tocsr()
        s = self.start[0] * self.ny + self.start[1]
        t = self.target[0] * self.ny + self.target[1]
        dist, pred = dijkstra(graph, indices=s, return_predecessors=True)
        if not np.isfinite(dist[t]):
            return None
        path = [t]
        while path[-1] != s:
            path.append(int(pred[path[-1]]))
        pts = tuple(self.centre(k // self.ny, k % self.ny) for k in reversed(path))
        total = float(sum(math.dist(p, q) for p, q in zip(pts, pts[1:])))
        return Route(pts, total, float(dist[t]) if speed_law else total)

    def shortest(self, clearance_m: float) -> Route | None:
        """The shortest route whose cells are all ``clearance_m`` clear (None when there is none)."""
        return self._route(clearance_m, speed_law=False, dmin_bar_m=1.0)

    def fastest(self, clearance_m: float, dmin_bar_m: float) -> Route | None:
        """The fastest route under v = min(1, clearance / dmin_bar_m) v_max, ``clearance_m`` clear."""
        return self._route(clearance_m, speed_law=True, dmin_bar_m=dmin_bar_m)
