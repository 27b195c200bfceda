"""Whether a goal is reachable at all: a grid search for a path of a disk through the world.

Used to tell a controller's deadlock from an impossible task: a world counts as feasible for a
configuration when a disk of radius R + D_s (the security zone, so that no echo on the way is
ever inside it and Pause never fires) can move from the start to the goal. The search is
conservative: a cell is free only if its centre has clearance radius + cell / sqrt(2), so the
polyline through 8-connected free cells keeps clearance >= radius everywhere.
"""

from __future__ import annotations

import math

import numpy as np

from nav_impl.sim.world import World


def reachable(
    world: World,
    start_xy: tuple[float, float],
    goal_xy: tuple[float, float],
    radius_m: float,
    cell_m: float = 0.05,
    margin_m: float = 1.5,
) -> bool:
    """Whether a disk of ``radius_m`` can travel from start to goal inside the bounding box of the
    world, start and goal, grown by ``margin_m``."""
    x0, y0, x1, y1 = world.bounds()
    xs = [x0, x1, start_xy[0], goal_xy[0]]
    ys = [y0, y1, start_xy[1], goal_xy[1]]
    lo_x, hi_x = min(xs) - margin_m, max(xs) + margin_m
    lo_y, hi_y = min(ys) - margin_m, max(ys) + margin_m
    nx, ny = int(math.ceil((hi_x - lo_x) / cell_m)) + 1, int(math.ceil((hi_y - lo_y) / cell_m)) + 1
    gx, gy = lo_x + cell_m * np.arange(nx), lo_y + cell_m * np.arange(ny)
    X, Y = np.meshgrid(gx, gy, indexing="ij")
    free = world.distance_to_points(X, Y) >= radius_m + cell_m / math.sqrt(2.0)

    def cell(p: tuple[float, float]) -> tuple[int, int]:
        return int(round((p[0] - lo_x) / cell_m)), int(round((p[1] - lo_y) / cell_m))

    s, g = cell(start_xy), cell(goal_xy)
    # The true start and goal may sit off the grid: they must themselves be clear.
    ends = world.distance_to_points(np.array([start_xy[0], goal_xy[0]]), np.array([start_xy[1], goal_xy[1]]))
    if not (free[s] and free[g] and (ends >= radius_m).all()):
        return False
    reach = np.zeros_like(free)
    reach[s] = True
    # Each pass either grows ``reach`` by at least one cell or returns: at most nx * ny passes.
    while True:
        grown = reach.copy()
        grown[1:, :] |= reach[:-1, :]
        grown[:-1, :] |= reach[1:, :]
        grown[:, 1:] |= reach[:, :-1]
        grown[:, :-1] |= reach[:, 1:]
        grown[1:, 1:] |= reach[:-1, :-1]
        grown[:-1, :-1] |= reach[1:, 1:]
        grown[1:, :-1] |= reach[:-1, 1:]
        grown[:-1, 1:] |= reach[1:, :-1]
        grown &= free
        if grown[g]:
            return True
        if (grown == reach).all():
            return False
        reach = grown
