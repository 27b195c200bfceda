"""Eq. 9's region index sets, derived from the sensor angles and the 60 degree sectors.

The forward half-plane [-pi/2, pi/2] is split into right, centre and left sectors of width
``sector_width_rad``. A sensor belongs to every closed sector its ray angle lies in, widened by
``sector_tol_rad`` (Table 1 rounds angles to 1e-3 rad, so delta_2 = 0.524 > pi/6 = 0.5236 is
read as lying on the left/centre boundary). That is how sensors 2 and 5 come to be shared.

Any array with a sensor in each sector works: a 360 degree ring's rear sensors belong to no
forward sector (they still count in D_min), and where no sensor lies on a sector boundary the
forward rectangle of Eq. 10-11 is bounded by the centre's outermost sensor on each side and the
side's next one outward. Whether that rectangle is sound for the array is an obligation
(GEOM-*, EQ10/EQ11), not an assumption: the proofs state it per array.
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
    for name, members, (lo, hi) in (
        ("left", left, (half, math.pi / 2)),
        ("centre", centre, (-half, half)),
        ("right", right, (-math.pi / 2, -half)),
    ):
        if not members:
            _reject(params, f"the {name} sector [{lo:.4f}, {hi:.4f}] rad (widened by sector_tol_rad={tol!r}) has no sensor")
    el = _edge(left, centre, deltas, 1.0, params)
    er = _edge(right, centre, deltas, -1.0, params)
    # The corner sensor is the next one outward (larger |delta|) in the same side region.
    cl = _next_outward(left, el, deltas, params)
    cr = _next_outward(right, er, deltas, params)
    return Regions(left=left, centre=centre, right=right, all=tuple(range(len(deltas))), edge_pair=(el, er), corner_pair=(cl, cr))


def _edge(side: tuple[int, ...], centre: tuple[int, ...], deltas: list[float], sign: float, params: Params) -> int:
    """The centre sensor that bounds the forward rectangle on one side: the one the side sector
    shares with the centre (Table 1's 2 and 5), or else the centre's outermost sensor on that side
    (a ring whose rays miss the sector boundary); Eq. 10 needs its ray off the body x-axis."""
    shared = sorted(set(side) & set(centre))
    if len(shared) > 1:
        _reject(params, "a side sector shares more than one sensor with the centre")
    if shared:
        return shared[0]
    own = [i for i in centre if sign * deltas[i] > 0.0]
    if not own:
        _reject(params, "the centre sector has no sensor on one side of the body x-axis (Eq. 10 needs one)")
    return max(own, key=lambda i: abs(deltas[i]))


def _next_outward(region: tuple[int, ...], edge: int, deltas: list[float], params: Params) -> int:
    outward = [i for i in region if abs(deltas[i]) > abs(deltas[edge])]
    if not outward:
        _reject(params, "a side region has no sensor outward of its edge sensor")
    return min(outward, key=lambda i: abs(deltas[i]))


def _reject(params: Params, why: str) -> NoReturn:
    """Reject a sensor array the region partition cannot use."""
    angles = [round(s.delta_rad, 4) for s in params.sensors.sonars]
    raise ParameterError(f"sensors={angles!r}: {why}")
