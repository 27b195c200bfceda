"""The sonar array of Table 1 as data: nothing else in navproof hard-codes eight sensors."""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class Sonar:
    """One sonar's mounting pose in the body frame (Table 1): position, height and ray angle."""

    x_m: float
    y_m: float
    height_m: float
    delta_rad: float

    @property
    def eq5_k_m2(self) -> float:
        """x_i^2 + y_i^2, the constant term of Eq. 5."""
        return self.x_m * self.x_m + self.y_m * self.y_m

    @property
    def eq5_c_m(self) -> float:
        """x_i cos(delta_i) + y_i sin(delta_i), the linear coefficient of Eq. 5 (halved)."""
        return self.x_m * math.cos(self.delta_rad) + self.y_m * math.sin(self.delta_rad)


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

    def is_mirror_symmetric(self, tol: float = 1e-9) -> bool:
        """Whether sensor N-1-i is sensor i reflected in the x-axis, for every i."""
        for i, s in enumerate(self.sonars):
            m = self.sonars[self.mirror_index(i)]
            if (
                abs(s.x_m - m.x_m) > tol
                or abs(s.y_m + m.y_m) > tol
                or abs(s.delta_rad + m.delta_rad) > tol
                or abs(s.height_m - m.height_m) > tol
            ):
                return False
        return True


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
