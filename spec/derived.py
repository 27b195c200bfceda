"""Every value derived from the parameters, computed in one place: the security zone R + D_s,
Eq. 5's per-sensor constants and its inverse, Eq. 10-11's d-bar and oP-bar, and Eq. 12's phi_0.

The controller, the z3 encodings, the fuzzers and the report all read these functions, so a
derived constant has one definition and every backend uses the same float operations on it.
"""

from __future__ import annotations

import decimal
import math
from dataclasses import dataclass
from fractions import Fraction

from spec.params import Params
from spec.regions import regions
from spec.sensors import Sonar


def zone_m(params: Params) -> float:
    """R + D_s, the radius of the security zone."""
    return params.robot_radius_m + params.security_distance_m


def phi0(params: Params) -> float:
    """Eq. 12: phi_0 = atan(omega_max / v_max), the heading where Eq. 16 switches branches."""
    return math.atan(params.omega_max_radps / params.v_max_mps)


def _eq5_k(s: Sonar) -> float:
    return s.x_m * s.x_m + s.y_m * s.y_m


def _eq5_c(s: Sonar) -> float:
    return s.x_m * math.cos(s.delta_rad) + s.y_m * math.sin(s.delta_rad)


def eq5_constants(params: Params) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """Per-sensor (k_i, c_i) with D_i = sqrt(d_i^2 + k_i + 2 d_i c_i): k_i = x_i^2 + y_i^2 and
    c_i = x_i cos(delta_i) + y_i sin(delta_i), so every backend does the same IEEE operations."""
    s = params.sensors.sonars
    return tuple(_eq5_k(x) for x in s), tuple(_eq5_c(x) for x in s)


def eq5_readings(k: float, c: float, distance: float | Fraction) -> tuple[float, float] | None:
    """Eq. 5 inverted: the readings d_- <= d_+ (nearest doubles, either may be negative) with
    sqrt(d^2 + k + 2 d c) = distance, i.e. d = -c -+ sqrt(c^2 - k + distance^2), from the exact
    values of k, c and distance (60 significant digits); None when no real reading gets there."""
    disc = Fraction(c) ** 2 - Fraction(k) + Fraction(distance) ** 2
    if disc < 0:
        return None
    with decimal.localcontext() as ctx:
        ctx.prec = 60
        root = _decimal(disc).sqrt()
        minus_c = -_decimal(Fraction(c))
        return float(minus_c - root), float(minus_c + root)


def _decimal(f: Fraction) -> decimal.Decimal:
    return decimal.Decimal(f.numerator) / decimal.Decimal(f.denominator)


@dataclass(frozen=True)
class RectangleDistances:
    """Eq. 10-11: readings d-bar_1, d-bar_2 at the tangent lines and centre distances oP-bar."""

    dbar1_m: float
    dbar2_m: float
    op1_m: float
    op2_m: float


def _dbar(params: Params, i: int) -> float:
    """Eq. 10: reading at which ray i meets the line y = +-(R + D_s) on its own side."""
    s = params.sensors[i]
    side = math.copysign(1.0, s.delta_rad)
    return (zone_m(params) - side * s.y_m) / (side * math.sin(s.delta_rad))


def _op(params: Params, i: int, d: float) -> float:
    """Eq. 11: the centre distance of ray i's point at reading d (Eq. 5)."""
    s = params.sensors[i]
    return math.sqrt(d * d + _eq5_k(s) + 2.0 * d * _eq5_c(s))


def rectangle_distances(params: Params) -> RectangleDistances:
    """d-bar_1, d-bar_2 from the left corner and edge sensors (1 and 2 in Table 1), and oP-bar."""
    reg = regions(params)
    c, e = reg.corner_pair[0], reg.edge_pair[0]
    d1, d2 = _dbar(params, c), _dbar(params, e)
    return RectangleDistances(dbar1_m=d1, dbar2_m=d2, op1_m=_op(params, c, d1), op2_m=_op(params, e, d2))


def param_values(params: Params) -> dict[str, float]:
    """Every value a rule's Param node can name: the scalar Params fields, oP1, oP2, phi_0 (Eq. 12) and
    oP1, oP2 at the open D_s of the passage reduction."""
    rect = rectangle_distances(params)
    values = {k: float(v) for k, v in params.to_dict().items() if k != "sensors"}
    values["op1_m"] = rect.op1_m
    values["op2_m"] = rect.op2_m
    values["phi0_rad"] = phi0(params)
    # oP1, oP2 at the open D_s of the passage reduction (spec.dsred): the tree's values outside a passage.
    rect_open = rectangle_distances(params.replace(security_distance_m=params.open_security_distance_m))
    values["op1_open_m"] = rect_open.op1_m
    values["op2_open_m"] = rect_open.op2_m
    return values


__all__ = [
    "RectangleDistances",
    "eq5_constants",
    "eq5_readings",
    "param_values",
    "phi0",
    "rectangle_distances",
    "zone_m",
]
