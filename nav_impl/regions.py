"""Eq. 9 numerically: the region minima of a batch of clipped distances (Eq. 10-11 are in spec.derived)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from nav_impl.geometry import Array
from spec.params import Params
from spec.regions import Regions, regions


@dataclass(frozen=True)
class RegionMinima:
    """Eq. 9 over a batch: D^L, D^C, D^R and D_min, each shaped like the batch."""

    DL: Array
    DC: Array
    DR: Array
    Dmin: Array


def region_minima(D: ArrayLike, params: Params, reg: Regions | None = None) -> RegionMinima:
    """Eq. 9 for clipped distances D[..., N]."""
    reg = reg or regions(params)
    D = np.asarray(D, dtype=float)

    def m(idx: tuple[int, ...]) -> Array:
        return np.min(D[..., list(idx)], axis=-1)

    return RegionMinima(DL=m(reg.left), DC=m(reg.centre), DR=m(reg.right), Dmin=m(reg.all))
