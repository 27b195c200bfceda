"""The sonar array of Table 1 as data: nothing else in navproof hard-codes eight sensors."""

from __future__ import annotations

import math
from dataclasses import dataclass

#: Allowed ranges (inclusive) of a sonar's mounting fields, as the parameter loader reads them.
SONAR_RANGES: dict[str, tuple[float, float]] = {
    "x_m": (-5.0, 5.0),
    "y_m": (-5.0, 5.0),
    "height_m": (0.0, 5.0),
    "delta_rad": (-math.pi, math.pi),
}


@dataclass(frozen=True)
class Sonar:
    """One sonar's mounting pose in the body frame (Table 1): position, height and ray angle."""

    x_m: float
    y_m: float
    height_m: float
    delta_rad: float


@dataclass(frozen=True)
class SensorArray:
    """An ordered sonar array; index i is the paper's sensor [i]."""

    sonars: tuple[Sonar, ...]

    def __len__(self) -> int:
        return len(self.sonars)

    def __getitem__(self, i: int) -> Sonar:
        return self.sonars[i]

    def mirror_index(self, i: int) -> int:
        """The sensor that mirrors sensor i across the body x-axis (i -> N-1-i)."""
        return len(self.sonars) - 1 - i


def _row(x: float, y: float, delta: float) -> Sonar:
    return Sonar(x_m=x, y_m=y, height_m=0.215, delta_rad=delta)


#: Table 1 of the paper, in its sensor order [0]..[7] (left side sensor first).
TABLE_1 = SensorArray(
    (
        _row(0.069, 0.136, 1.571),
        _row(0.114, 0.119, 0.873),
        _row(0.148, 0.078, 0.524),
        _row(0.166, 0.027, 0.175),
        _row(0.166, -0.027, -0.175),
        _row(0.148, -0.078, -0.524),
        _row(0.114, -0.119, -0.873),
        _row(0.069, -0.136, -1.571),
    )
)
