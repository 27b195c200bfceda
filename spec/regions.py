"""Eq. 9's region index sets, derived from the sensor angles and the 60 degree sectors.

The forward half-plane [-pi/2, pi/2] is split into right, centre and left sectors of width
``sector_width_rad``. A sensor belongs to every closed sector its ray angle lies in, widened by
``sector_tol_rad`` (Table 1 rounds angles to 1e-3 rad, so delta_2 = 0.524 > pi/6 = 0.5236 is
read as lying on the left/centre boundary). That is how sensors 2 and 5 come to be shared.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NoReturn

from spec.errors import ParameterError
from spec.params import Params


@dataclass(frozen=True)
class Regions:
    """Index sets of Eq. 9 plus the sensor pairs Eq. 10-11 and the forward test use."""

    left: tuple[int, ...]
    centre: tuple[int, ...]
    right: tuple[int, ...]
    all: tuple[int, ...]
    edge_pair: tuple[int, int]  # sensors shared by a side and the centre: (2, 5) in Table 1
    corner_pair: tuple[int, int]  # the next sensors outward from the edge pair: (1, 6)


def _in_sector(angle: float, lo: float, hi: float, tol: float) -> bool:
    return lo - tol <= angle <= hi + tol


def regions(params: Params) -> Regions:
    """Derive Eq. 9's index sets and the Eq. 10 sensor pairs from the sensor angles."""
    half = params.sector_width_rad / 2
    tol = params.sector_tol_rad
    deltas = [s.delta_rad for s in params.sensors.sonars]
    left = tuple(i for i, a in enumerate(deltas) if _in_sector(a, half, math.pi / 2, tol))
    centre = tuple(i for i, a in enumerate(deltas) if _in_sector(a, -half, half, tol))
    right = tuple(i for i, a in enumerate(deltas) if _in_sector(a, -math.pi / 2, -half, tol))
    left_edges = sorted(set(left) & set(centre))
    right_edges = sorted(set(right) & set(centre))
    for name, members, (lo, hi) in (
        ("left", left, (half, math.pi / 2)),
        ("centre", centre, (-half, half)),
        ("right", right, (-math.pi / 2, -half)),
    ):
        if not members:
            _reject(params, f"the {name} sector [{lo:.4f}, {hi:.4f}] rad (widened by sector_tol_rad={tol!r}) has no sensor")
    if len(left_edges) != 1 or len(right_edges) != 1:
        _reject(params, "each side sector must share exactly one sensor with the centre")
    el, er = left_edges[0], right_edges[0]
    # The corner sensor is the next one outward (larger |delta|) in the same side region.
    cl = _next_outward(left, el, deltas, params)
    cr = _next_outward(right, er, deltas, params)
    return Regions(left=left, centre=centre, right=right, all=tuple(range(len(deltas))), edge_pair=(el, er), corner_pair=(cl, cr))


def _next_outward(region: tuple[int, ...], edge: int, deltas: list[float], params: Params) -> int:
    outward = [i for i in region if abs(deltas[i]) > abs(deltas[edge])]
    if not outward:
        _reject(params, "a side region has no sensor outward of its edge sensor")
    return min(outward, key=lambda i: abs(deltas[i]))


def _reject(params: Params, why: str) -> NoReturn:
    """Reject a sensor array the region partition cannot use."""
    angles = [round(s.delta_rad, 4) for s in params.sensors.sonars]
    raise ParameterError(f"sensors={angles!r}: {why}")
