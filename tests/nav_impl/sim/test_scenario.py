"""Scenario files: exact round trip, shipped paper world, overrides, and one-line errors for bad files."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from nav_impl.sim.scenario import (
    MAX_BYTES,
    MAX_OBSTACLES,
    Scenario,
    load_scenario,
    loads_scenario,
    scenario_from_dict,
    shipped_scenario,
)
from nav_impl.sim.sonar import sonar_model
from nav_impl.sim.world import Circle, Segment, World, box
from spec.errors import InputError, VersionError
from spec.ranges import WORLD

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
    assert sc.start == (0.0, 0.0, 0.0) and sc.goal == (5.5, 3.5) and len(sc.world.obstacles) >= 10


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
        (_with(expected={"outcome": ["collision"]}), "expected.outcome"),
        (_with(world={"obstacles": [{"type": ["circle"]}]}), r"world.obstacles\[0\].type"),
        (_with(world={"obstacles": [{"type": {"circle": 1}}]}), r"world.obstacles\[0\].type"),
        (_with(format_version=True), "format_version"),
        (_with(format_version=1.0), "format_version"),
        (_with(format_version="1"), "format_version"),
        (_with(start=[1e308, 0.0, 0.0]), r"start\[0\]"),
        (_with(start=[0.0, 0.0, 1e308]), r"start\[2\]"),
        (_with(goal=[0.0, -1e308]), r"goal\[1\]"),
        (_with(seed=2**80), "seed"),
        (_with(seed=1.5), "seed"),
        (_with(name=["x"]), "name"),
        (_with(law={"arc": 1}), "law"),
        (_with(policy=None), "policy"),
        (_with(variant=["corrected"]), "variant"),
        (_with(params=[]), "params"),
        (_with(params={"sensors": {"x_m": 0}}), "params.sensors"),
        (_with(sonar="ray"), "sonar"),
        (_with(sonar={"model": "ray", "noise_std_m": [0.1]}), "sonar.noise_std_m"),
        (_with(limits=[1]), "limits"),
        (_with(limits={"time_limit_s": 1e308}), "limits.time_limit_s"),
        (_with(world={"obstacles": {"type": "circle"}}), "world.obstacles"),
        (_with(world={"obstacles": ["circle"]}), r"world.obstacles\[0\]"),
        (_with(world={"obstacles": [{"type": "circle", "x_m": 1e9, "y_m": 0, "radius_m": 1}]}), r"world.obstacles\[0\].x_m"),
        (_with(world={"obstacles": [{"type": "circle", "x_m": 5, "y_m": 0, "radius_m": 0}]}), r"world.obstacles\[0\].radius_m"),
        (
            _with(world={"obstacles": [{"type": "circle", "x_m": 5, "y_m": 0, "radius_m": True}]}),
            r"world.obstacles\[0\].radius_m",
        ),
        (_with(world={"obstacles": [{"type": "segment", "a": [5, 1], "b": [5, 1]}]}), r"world.obstacles\[0\].b"),
        (_with(world={"obstacles": [{"type": "segment", "a": [5, 1], "b": [5, 1 + 1e-9]}]}), r"world.obstacles\[0\].b"),
        (
            _with(world={"obstacles": [{"type": "polygon", "vertices": [[5, 1], [6, 1], [6, 1], [5, 2]]}]}),
            r"world.obstacles\[0\].vertices\[2\]",
        ),
        (_with(world={"obstacles": [{"type": "polygon", "vertices": [[5, 1], [6, 1]]}]}), r"world.obstacles\[0\].vertices"),
        (_with(world={"obstacles": [{"type": "polygon", "vertices": "abc"}]}), r"world.obstacles\[0\].vertices"),
        (
            _with(world={"obstacles": [{"type": "polygon", "vertices": [[5, 1], [6, 1], [7, 1]]}]}),
            r"world.obstacles\[0\].vertices",
        ),
        (
            _with(world={"obstacles": [{"type": "polygon", "vertices": [[5, 1], [6, 2], [6, 1], [5, 2]]}]}),
            r"world.obstacles\[0\].vertices",
        ),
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


def test_closing_vertex_is_dropped() -> None:
    """A polygon whose last vertex repeats the first (a closed ring) loads as the open ring."""
    ring = [[5.0, 1.0], [6.0, 1.0], [6.0, 2.0], [5.0, 1.0]]
    sc = scenario_from_dict(_with(world={"obstacles": [{"type": "polygon", "vertices": ring}]}))
    assert sc.world.obstacles[0].vertices_m == ((5.0, 1.0), (6.0, 1.0), (6.0, 2.0))  # type: ignore[union-attr]


def test_closed_ring_polygon_runs_to_an_outcome() -> None:
    """A scenario with a closed-ring polygon (which used to hang the contact search) finishes."""
    ring = [[0.6, -0.5], [1.2, -0.5], [1.2, 0.5], [0.6, 0.5], [0.6, -0.5]]
    sc = scenario_from_dict(_with(world={"obstacles": [{"type": "polygon", "vertices": ring}]}, limits={"time_limit_s": 5.0}))
    assert sc.run().outcome in {"reached", "collision", "deadlock", "timeout"}


@pytest.mark.parametrize("literal", ["NaN", "Infinity", "-Infinity"])
def test_non_finite_literals_are_rejected_at_parse(literal: str) -> None:
    """NaN and Infinity literals are a one-line InputError naming the literal."""
    text = json.dumps(_with(goal=[2.0, 0.0])).replace("[2.0, 0.0]", f"[2.0, {literal}]")
    with pytest.raises(InputError, match=f"{literal} is not a JSON number"):
        loads_scenario(text, "x.json")


def test_deep_nesting_is_an_input_error() -> None:
    """JSON nested 100000 levels deep is an InputError, not a RecursionError."""
    with pytest.raises(InputError, match="nested deeper"):
        loads_scenario("[" * 100_000 + "]" * 100_000, "x.json")


def test_brackets_inside_strings_do_not_count_as_nesting() -> None:
    """A name made of brackets does not trip the nesting bound."""
    sc = scenario_from_dict(json.loads(json.dumps(_with(name="[" * 100))))
    assert loads_scenario(json.dumps(_with(name="[" * 100))).name == sc.name


def test_huge_number_literal_is_an_input_error() -> None:
    """An integer literal of 5000 digits is a one-line InputError."""
    with pytest.raises(InputError, match="^scenario="):
        loads_scenario(json.dumps(_with(seed=0)).replace('"seed": 0', '"seed": ' + "9" * 5000), "x.json")


def test_huge_file_is_refused_before_reading(tmp_path: Path) -> None:
    """A file larger than MAX_BYTES is an InputError naming its size."""
    f = tmp_path / "big.json"
    f.write_text(" " * (MAX_BYTES + 1))
    with pytest.raises(InputError, match="more than the"):
        load_scenario(f)


def test_non_utf8_file_is_an_input_error(tmp_path: Path) -> None:
    """A file with bytes that are not UTF-8 is a one-line InputError naming the byte offset."""
    f = tmp_path / "latin1.json"
    f.write_bytes(json.dumps(_with(name="cafe")).encode().replace(b"cafe", b"caf\xe9"))
    with pytest.raises(InputError, match="not UTF-8"):
        load_scenario(f)


def test_too_many_obstacles_is_an_input_error() -> None:
    """A world of more than MAX_OBSTACLES obstacles is rejected before any is built."""
    obs = [{"type": "circle", "x_m": 5.0, "y_m": 5.0, "radius_m": 0.1}] * (MAX_OBSTACLES + 1)
    with pytest.raises(InputError, match="^world.obstacles="):
        scenario_from_dict(_with(world={"obstacles": obs}))


def test_accepted_ranges_are_the_range_table() -> None:
    """A start coordinate at WORLD's bound loads and one just past it does not."""
    lo, hi = WORLD["coordinate_m"]
    far = {"obstacles": [{"type": "circle", "x_m": 0.0, "y_m": 0.0, "radius_m": 0.1}]}
    assert scenario_from_dict(_with(start=[hi, 0.0, 0.0], goal=[lo, 0.0], world=far)).start[0] == hi
    with pytest.raises(InputError, match=r"^start\[0\]"):
        scenario_from_dict(_with(start=[math.nextafter(hi, math.inf), 0.0, 0.0], world=far))


_JSON = st.recursive(
    st.none() | st.booleans() | st.integers() | st.floats(allow_nan=False) | st.text(max_size=5),
    lambda inner: st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=5), inner, max_size=4),
    max_leaves=12,
)
_PATHS = [
    *BASE,
    "variant",
    "law",
    "policy",
    "params",
    "sonar",
    "seed",
    "limits",
    "expected",
    "name",
    "world.obstacles.0",
    "world.obstacles.0.type",
    "world.obstacles.0.x_m",
    "world.obstacles.0.radius_m",
]


@settings(max_examples=300, deadline=None)
@given(st.sampled_from(_PATHS), _JSON)
def test_any_field_value_loads_or_is_one_line_error(path: str, value: object) -> None:
    """Any JSON value put at any field either loads or raises a one-line InputError/VersionError."""
    doc = _with()
    *parents, last = path.split(".")
    node: Any = doc
    for key in parents:
        node = node[int(key)] if key.isdigit() else node[key]
    node[int(last) if last.isdigit() else last] = value
    try:
        scenario_from_dict(doc)
    except (InputError, VersionError) as exc:
        assert "\n" not in str(exc)
