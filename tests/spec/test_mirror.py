"""The mirror map of a sensor array, derived from the sensor poses (spec.sensors.mirror_map)."""

from __future__ import annotations

import math

import pytest

from spec.errors import ParameterError
from spec.params import CORRECTED, PAPER, Params
from spec.sensors import TABLE_1, SensorArray, Sonar


def _ring(n: int) -> Params:
    """A uniform ring of ``n`` sonars at 0.2 m, sensor k at angle pi - 2 pi k / n (not ordered i <-> N-1-i)."""
    angles = [math.pi - k * (2 * math.pi / n) for k in range(n)]
    return CORRECTED.replace(sensors=SensorArray(tuple(Sonar(0.2 * math.cos(a), 0.2 * math.sin(a), 0.2, a) for a in angles)))


def test_table_1_mirrors_i_to_n_minus_1_minus_i() -> None:
    """Table 1, written in mirror order, maps sensor i to sensor 7 - i."""
    assert TABLE_1.mirror_map() == tuple(range(7, -1, -1))


def test_ring_maps_the_rear_and_front_rays_to_themselves() -> None:
    """A ring with sensors at pi and 0 maps each onto itself and sensor k onto sensor n - k."""
    m = _ring(16).sensors.mirror_map()
    assert m == tuple((16 - k) % 16 for k in range(16))


def test_shuffled_array_maps_each_sensor_to_its_reflection() -> None:
    """Reordering Table 1 reorders its mirror map: each sensor maps to the sensor at its reflection."""
    order = (3, 0, 6, 1, 7, 2, 5, 4)
    array = SensorArray(tuple(TABLE_1[i] for i in order))
    m = array.mirror_map()
    for i, j in enumerate(m):
        assert (array[j].delta_rad, array[j].y_m) == (-array[i].delta_rad, -array[i].y_m)


def test_array_without_mirror_is_one_line_error_naming_the_sensor() -> None:
    """Moving one sensor of Table 1 off its mirror pose is a ParameterError naming that sensor."""
    moved = tuple(replace_delta(s, 0.3) if i == 2 else s for i, s in enumerate(TABLE_1.sonars))
    with pytest.raises(ParameterError, match=r"^sensors\[2\]: .*no left-right mirror$") as err:
        SensorArray(moved).mirror_map()
    assert "\n" not in str(err.value)


def replace_delta(s: Sonar, delta: float) -> Sonar:
    """``s`` with its ray at ``delta``."""
    return Sonar(s.x_m, s.y_m, s.height_m, delta)


def test_mirror_property_is_proved_on_an_array_not_in_mirror_order() -> None:
    """SUP-MIRROR is proved for corrected on a shuffled Table 1 (the map comes from the poses)."""
    from proofs.results import Verdict
    from proofs.smt.prove import decide
    from spec.properties import BY_ID
    from spec.supervisor import supervisor_tree

    params = PAPER.replace(sensors=SensorArray(tuple(TABLE_1[i] for i in (3, 0, 6, 1, 7, 2, 5, 4))))
    out = decide(BY_ID["SUP-MIRROR"], supervisor_tree("corrected", params), params, 120.0)
    assert out.verdict is Verdict.proved, out.message
