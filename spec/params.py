"""Controller and robot parameters as one frozen dataclass, with the paper's values and a loader.

Units are in the field names. Values come from Section 4.1 and Table 1 of the paper unless a
field's comment says why another value was chosen.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from spec.errors import ParameterError
from spec.ranges import check_fields, checked
from spec.sensors import SONAR_RANGES, TABLE_1, SensorArray, Sonar
from spec.tomlfile import read_toml


@dataclass(frozen=True)
class Params:
    """Everything the supervisor, velocity law, policy and simulator read.

    Footprint: the body frame's origin is the robot centre (the paper calls it the mid point of
    the rear axle, but R = 0.22 m = l_1 / 2 is "the minimum circle that contains the robot" about
    that origin, and Table 1 puts the front sonar ring at x <= 0.166 m, inside half the length),
    so the 0.44 x 0.38 m rectangle spans x in [-l_1/2, l_1/2] + footprint_x_offset_m and
    y in [-l_2/2, l_2/2].

    Velocities: the OCR reads "v_max = 0.523 rad/s, respectively", which has lost one value.
    0.523 rad/s (30 deg/s) is read as omega_max; v_max = 0.3 m/s is chosen as a conservative
    P3-DX indoor speed near people (the base tops out at 1.2 m/s) that also keeps one control
    period of travel (0.03 m) inside the security distance D_s.

    Goal tolerance: the paper's "rho ~ 0" has no number; 0.05 m is chosen because the paper's
    final pose (5.466, 3.496) lies 0.034 m from its target (5.5, 3.5).
    """

    sensors: SensorArray = TABLE_1
    length_m: float = 0.44  # l_1, Section 4.1
    width_m: float = 0.38  # l_2, Section 4.1
    footprint_x_offset_m: float = 0.0  # rectangle centre on the body x-axis (see docstring)
    robot_radius_m: float = 0.22  # R, Section 3.1
    security_distance_m: float = 0.1  # D_s
    threshold_m: float = 4.0  # R_th: D_i is clipped here
    dbar_m: float = 0.3  # D-bar, the turn preference margin
    dmin_bar_m: float = 4.0  # d-bar_min of Eq. 15
    period_s: float = 0.1  # control loop time, Section 4.1
    v_max_mps: float = 0.3  # see docstring
    omega_max_radps: float = 0.523  # see docstring
    goal_tol_m: float = 0.05  # "rho ~ 0", see docstring
    range_max_m: float = 5.0  # P3-DX sonar maximum range (raw readings d_i)
    sector_width_rad: float = math.pi / 3  # the three 60 degree regions of Fig. 6
    sector_tol_rad: float = 1e-3  # Table 1 angles are rounded to 1e-3 rad
    lookahead_m: float = 1.0  # direction policy: distance of the steering point
    # The run-time D_s reduction (spec.dsred): 0 is none. With a positive passage width w, D_s
    # (security_distance_m, what every property is held to) is the reduced value in a passage
    # and open_security_distance_m the value elsewhere.
    passage_width_m: float = 0.0
    open_security_distance_m: float = 0.0

    def __post_init__(self) -> None:
        check_fields(self, RANGES, ParameterError)
        if len(self.sensors) < 2:
            raise ParameterError(f"sensors={len(self.sensors)!r}: need at least 2 sonars")
        if self.dbar_m >= self.threshold_m:
            raise ParameterError(f"dbar_m={self.dbar_m!r}: must be below threshold_m={self.threshold_m!r} (paper: D-bar < R_th)")

    def replace(self, **changes: Any) -> Params:
        """A copy with some fields changed, validated like any other."""
        return dataclasses.replace(self, **changes)

    def to_dict(self) -> dict[str, Any]:
        """Plain data (TOML/JSON friendly), sensors as a list of tables."""
        out: dict[str, Any] = {f.name: getattr(self, f.name) for f in dataclasses.fields(self) if f.name != "sensors"}
        out["sensors"] = [dataclasses.asdict(s) for s in self.sensors.sonars]
        return out


#: Allowed ranges (inclusive) of every scalar field: the constructor, the loader and the
#: parametric proofs (spec.properties.PARAMETRIC_BOX) all read this one table.
RANGES: dict[str, tuple[float, float]] = {
    "length_m": (0.05, 5.0),
    "width_m": (0.05, 5.0),
    "footprint_x_offset_m": (-2.0, 2.0),
    "robot_radius_m": (0.01, 5.0),
    "security_distance_m": (0.0, 5.0),
    "threshold_m": (0.1, 100.0),
    "dbar_m": (0.0, 100.0),
    "dmin_bar_m": (0.01, 100.0),
    "period_s": (0.001, 10.0),
    "v_max_mps": (0.001, 10.0),
    "omega_max_radps": (0.001, 20.0),
    "goal_tol_m": (0.0, 10.0),
    "range_max_m": (0.1, 100.0),
    "sector_width_rad": (0.01, math.pi),
    "sector_tol_rad": (0.0, 0.1),
    "lookahead_m": (0.01, 100.0),
    "passage_width_m": (0.0, 100.0),
    "open_security_distance_m": (0.0, 5.0),
}

#: The paper's configuration (Section 4.1, Table 1).
PAPER = Params()

#: The paper's configuration with its run-time D_s reduction for a narrow passage (line 252: "by
#: reducing D_s to a small value"; spec.dsred), at navproof's reading: D_s = 0.1 m (the paper's)
#: away from passages; in a passage D_s_min = 0.01 m, the largest with which the robot's centre
#: line passes the narrowest generated doorway (0.46 m >= 2 (R + D_s_min)); the passage test's
#: width w = 0.64 m = 2 (R + D_s), the widest gap the unreduced zone cannot pass.
PAPER_DSRED = Params(security_distance_m=0.01, open_security_distance_m=0.1, passage_width_m=0.64)

#: navproof's own configuration: R is raised to enclose the footprint's corners
#: (half-diagonal 0.2907 m > 0.22 m, see GEOM-FOOTPRINT), everything else as in the paper.
CORRECTED = Params(robot_radius_m=0.30)


def params_from_dict(data: dict[str, Any], base: Params = PAPER) -> Params:
    """Params from plain data over a base; unknown keys, wrong types and ranges are rejected."""
    changes: dict[str, Any] = {}
    for key, value in data.items():
        if key == "sensors":
            changes["sensors"] = _sensors_from_list(value)
        elif key in RANGES:
            changes[key] = checked(key, value, *RANGES[key], error=ParameterError)
        else:
            allowed = ", ".join(sorted([*RANGES, "sensors"]))
            raise ParameterError(f"{key}={value!r}: unknown parameter (allowed: {allowed})")
    params = dataclasses.replace(base, **changes)
    # A sensor layout the region partition cannot use (an empty sector, no shared edge sensor)
    # is rejected here, by the loader, so that every command fails before any work starts.
    from spec.regions import regions  # spec.regions reads Params: imported here, not at the top

    regions(params)
    return params


def _sensors_from_list(value: object) -> SensorArray:
    if not isinstance(value, list) or not value:
        raise ParameterError(f"sensors={value!r}: expected a non-empty array of tables")
    sonars = []
    for i, row in enumerate(value):
        if not isinstance(row, dict):
            raise ParameterError(f"sensors[{i}]={row!r}: expected a table with keys {sorted(SONAR_RANGES)}")
        unknown = set(row) - set(SONAR_RANGES)
        if unknown:
            key = sorted(unknown)[0]
            raise ParameterError(f"sensors[{i}].{key}={row[key]!r}: unknown key (allowed: {', '.join(sorted(SONAR_RANGES))})")
        missing = set(SONAR_RANGES) - set(row)
        if missing:
            raise ParameterError(f"sensors[{i}].{sorted(missing)[0]}=None: missing key")
        sonars.append(
            Sonar(**{k: checked(f"sensors[{i}].{k}", row[k], *r, error=ParameterError) for k, r in SONAR_RANGES.items()})
        )
    return SensorArray(tuple(sonars))


def load_params(path: str | Path, base: Params = PAPER) -> Params:
    """Params from a TOML file of top-level keys (and an optional [[sensors]] array) over base."""
    return params_from_dict(read_toml(path, "params", ParameterError), base)


__all__ = ["CORRECTED", "PAPER", "PAPER_DSRED", "RANGES", "Params", "load_params", "params_from_dict"]
