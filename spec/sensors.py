"""The sonar array of Table 1 as data: nothing else in navproof hard-codes eight sensors."""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cache

from spec.errors import ParameterError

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

    def mirror_map(self) -> tuple[int, ...]:
        """Sensor i -> the sensor at i's reflection across the body x-axis (ray angle -delta,
        position (x, -y), same height), derived from the mounting poses in any order; a
        ParameterError names the first sensor without exactly one mirror image."""
        return _mirror_map(self)

    def mirror_index(self, i: int) -> int:
        """The sensor that mirrors sensor i across the body x-axis (``mirror_map()[i]``)."""
        return self.mirror_map()[i]


#: How far a reflected sensor may sit from its image and still count as it: Table 1 rounds
#: angles to 1e-3 rad and positions to 1e-3 m, so its sensors 1 and 6 mirror only within that.
MIRROR_TOL_RAD = 1e-3
MIRROR_TOL_M = 1e-3


def _angle_gap(a: float, b: float) -> float:
    """The distance of two angles on the circle (pi and -pi are one ray)."""
    return abs(math.remainder(a - b, math.tau))


@cache
def _mirror_map(array: SensorArray) -> tuple[int, ...]:
    out = []
    for i, s in enumerate(array.sonars):
        images = [
            j
            for j, t in enumerate(array.sonars)
            if _angle_gap(t.delta_rad, -s.delta_rad) <= MIRROR_TOL_RAD
            and abs(t.x_m - s.x_m) <= MIRROR_TOL_M
            and abs(t.y_m + s.y_m) <= MIRROR_TOL_M
            and abs(t.height_m - s.height_m) <= MIRROR_TOL_M
        ]
        if len(images) != 1:
            why = "no sensor sits at" if not images else f"sensors {images!r} all sit at"
            raise ParameterError(
                f"sensors[{i}]: x_m={s.x_m!r}, y_m={s.y_m!r}, delta_rad={s.delta_rad!r}: {why} its mirror image "
                f"(x_m={s.x_m!r}, y_m={-s.y_m!r}, delta_rad={-s.delta_rad!r}, within {MIRROR_TOL_M!r} m and "
                f"{MIRROR_TOL_RAD!r} rad): the array has no left-right mirror"
            )
        out.append(images[0])
    return tuple(out)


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
