"""Scenario files: exact round trip, shipped paper world, overrides, and one-line errors for bad files."""

from __future__ import annotations

import json
import math

import pytest

from nav_impl.sim.scenario import Scenario, loads_scenario, scenario_from_dict, shipped_scenario
from nav_impl.sim.sonar import sonar_model
from nav_impl.sim.world import Circle, Segment, World, box
from spec.errors import InputError, VersionError

BASE = {
    "format": "navproof-scenario",
    "format_version": 1,
    "start": [0.0, 0.0, 0.0],
    "goal": [2.0, 0.0],
    "world": {"obstacles": [{"type": "circle", "x_m": 1.0, "y_m": 0.5, "radius_m": 0.1}]},
}


def _with(**changes: object) -> dict:
    doc = json.loads(json.dumps(BASE))
    doc.update(changes)
    return doc


def test_round_trip_is_exact() -> None:
    """A scenario written and read back has the same world, floats and run digest."""
    sc = Scenario(
        World((Circle(1.1, 0.3333333333333333, 0.1), Segment(0.0, -1.0, 3.0, -1.1), box(2.0, 0.7, 0.1, 0.2, 0.3))),
        (0.0, 0.1, 0.2),
        (2.5, 0.1),
        sonar=sonar_model("cone", noise_std_m=0.01),
        seed=5,
    )
    ep = sc.run()
    back = loads_scenario(sc.with_expected(ep).dumps("0.1.0"))
    assert back.world == sc.world and back.params == sc.params and back.sonar == sc.sonar
    assert back.run().digest() == ep.digest() == back.expected.digest  # type: ignore[union-attr]


def test_paper_world_ships_with_the_package() -> None:
    """The Section 4 world loads from package data with the paper's start and target."""
    sc = shipped_scenario("paper")
    assert sc.start == (0.0, 0.0, 0.0) and sc.goal == (5.5, 3.5) and len(sc.world.obstacles) > 10


def test_variant_override_takes_that_configuration() -> None:
    """Loading with variant='printed' runs printed with the Eq. 16 law at the paper's parameters."""
    sc = scenario_from_dict(BASE, variant="printed")
    assert (sc.variant, sc.law, sc.params.robot_radius_m) == ("printed", "eq16", 0.22)


@pytest.mark.parametrize(
    ("doc", "field"),
    [
        (_with(format_version=2), "format_version"),
        (_with(format="other"), "format"),
        ({k: v for k, v in BASE.items() if k != "start"}, "start"),
        (_with(goal=[1.0]), "goal"),
        (
            _with(world={"obstacles": [{"type": "circle", "x_m": 1.0, "y_m": 0.5, "radius_m": -1}]}),
            r"world.obstacles\[0\].radius_m",
        ),
        (_with(world={"obstacles": [{"type": "blob"}]}), r"world.obstacles\[0\].type"),
        (_with(world={"obstacles": [{"type": "segment", "a": [0, 1], "b": [0, "x"]}]}), r"world.obstacles\[0\].b\[1\]"),
        (_with(world={}), "world.obstacles"),
        (_with(variant="fast"), "variant"),
        (_with(params={"robot_radius_m": -2}), "params.robot_radius_m"),
        (_with(sonar={"model": "lidar"}), "sonar.model"),
        (_with(sonar={"model": "cone", "aperture_rad": -1}), "sonar.aperture_rad"),
        (_with(limits={"stall_s": "long"}), "limits.stall_s"),
        (_with(seed=-1), "seed"),
        (_with(extra=1), "extra"),
        (_with(start=[1.0, 0.5, 0.0]), "start"),
        (_with(expected={"outcome": "won"}), "expected.outcome"),
    ],
)
def test_bad_documents_name_the_field(doc: dict, field: str) -> None:
    """Every defect is one InputError (VersionError for format_version) whose message starts at the field."""
    with pytest.raises((InputError, VersionError), match=f"^{field}") as err:
        scenario_from_dict(doc)
    assert "\n" not in str(err.value)


def test_incompatible_version_is_a_version_error() -> None:
    """A file of another format_version raises VersionError."""
    with pytest.raises(VersionError):
        scenario_from_dict(_with(format_version=99))


def test_malformed_json_is_one_line() -> None:
    """Text that is not JSON is an InputError with line and column."""
    with pytest.raises(InputError, match="line 1 column"):
        loads_scenario("{not json", "x.json")


def test_fields_are_floats() -> None:
    """Integer coordinates in a file become floats (so runs do not depend on how numbers were typed)."""
    sc = scenario_from_dict(_with(start=[0, 0, 0], goal=[2, 0]))
    assert all(isinstance(v, float) for v in (*sc.start, *sc.goal)) and math.isfinite(sc.start[0])
