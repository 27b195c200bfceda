"""Parameter files: valid ones load, bad ones are rejected with a message naming key and value."""

from __future__ import annotations

import itertools
import math
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from spec.errors import ParameterError
from spec.params import CORRECTED, PAPER, RANGES, Params, load_params, params_from_dict
from spec.properties import PARAMETRIC_BOX
from spec.tomlfile import MAX_BYTES


def _write(tmp_path: Path, text: str) -> Path:
    p = tmp_path / "p.toml"
    p.write_text(text)
    return p


def test_file_overrides_only_named_keys(tmp_path: Path) -> None:
    """A file that sets one key changes that key and keeps the base's other values."""
    got = load_params(_write(tmp_path, "security_distance_m = 0.05\n"), PAPER)
    assert got.security_distance_m == 0.05 and got.replace(security_distance_m=0.1) == PAPER


def test_unknown_key_is_named(tmp_path: Path) -> None:
    """An unknown key is rejected and the message names it with its value."""
    with pytest.raises(ParameterError, match=r"^vmax=0\.3: unknown parameter"):
        load_params(_write(tmp_path, "vmax = 0.3\n"))


def test_wrong_type_is_named(tmp_path: Path) -> None:
    """A string where a number belongs is rejected with the key, the value and the range."""
    with pytest.raises(ParameterError, match=r"^v_max_mps='fast': expected a number in \[0\.001, 10\.0\]"):
        load_params(_write(tmp_path, 'v_max_mps = "fast"\n'))


def test_out_of_range_is_named(tmp_path: Path) -> None:
    """A negative security distance is rejected with the allowed range."""
    with pytest.raises(ParameterError, match=r"^security_distance_m=-0\.1: out of range \[0\.0, 5\.0\]"):
        load_params(_write(tmp_path, "security_distance_m = -0.1\n"))


def test_boolean_is_not_a_number(tmp_path: Path) -> None:
    """TOML true is not accepted as a number."""
    with pytest.raises(ParameterError, match=r"^period_s=True"):
        load_params(_write(tmp_path, "period_s = true\n"))


def test_malformed_toml_is_one_error(tmp_path: Path) -> None:
    """A file that is not TOML gives a ParameterError naming the file."""
    with pytest.raises(ParameterError, match=r"^params='.*p\.toml': not valid TOML"):
        load_params(_write(tmp_path, "R = = 1\n"))


def test_missing_file_is_one_error(tmp_path: Path) -> None:
    """A file that does not exist gives a ParameterError, not an OSError."""
    with pytest.raises(ParameterError, match="cannot read"):
        load_params(tmp_path / "nope.toml")


def test_sensor_table_loads(tmp_path: Path) -> None:
    """A [[sensors]] array replaces the array, and its size is not fixed at eight."""
    rows = "".join(
        f"[[sensors]]\nx_m = 0.1\ny_m = {y}\nheight_m = 0.2\ndelta_rad = {a}\n"
        for y, a in [(0.1, 1.5), (0.08, 0.9), (0.05, 0.5236), (0.0, 0.0), (-0.05, -0.5236), (-0.08, -0.9), (-0.1, -1.5)]
    )
    got = load_params(_write(tmp_path, rows))
    assert len(got.sensors) == 7


def test_sensor_unknown_key_is_named(tmp_path: Path) -> None:
    """An unknown key inside a sensor row is named with its row index."""
    with pytest.raises(ParameterError, match=r"^sensors\[0\]\.angle=1\.0: unknown key"):
        load_params(_write(tmp_path, "[[sensors]]\nx_m=0.1\ny_m=0.1\nheight_m=0.2\nangle=1.0\n"))


def test_dbar_must_be_below_threshold() -> None:
    """The paper's D-bar < R_th is enforced."""
    with pytest.raises(ParameterError, match="dbar_m=5.0"):
        Params(dbar_m=5.0)


def test_corrected_differs_from_paper_only_in_radius() -> None:
    """navproof's configuration changes R and nothing else, so comparisons with the paper are fair."""
    assert CORRECTED.replace(robot_radius_m=PAPER.robot_radius_m) == PAPER


def test_parametric_box_is_exactly_the_loaders_range() -> None:
    """Every corner of SUP-PARAMETRIC's box (with D-bar < R_th) loads, and one double beyond any side is rejected."""
    for corner in itertools.product(*PARAMETRIC_BOX.values()):
        values = dict(zip(PARAMETRIC_BOX, corner))
        if values["dbar_m"] < values["threshold_m"]:
            assert params_from_dict(values).to_dict().items() >= values.items()
    for name, (lo, hi) in PARAMETRIC_BOX.items():
        for outside in (math.nextafter(lo, -math.inf), math.nextafter(hi, math.inf)):
            with pytest.raises(ParameterError, match=f"^{name}="):
                params_from_dict({name: outside})


def test_sensor_layout_with_an_empty_sector_is_rejected_by_the_loader(tmp_path: Path) -> None:
    """A [[sensors]] file leaving the 60 degree left sector empty fails at load, naming that sector."""
    rows = "".join(
        f"[[sensors]]\nx_m = 0.1\ny_m = 0.0\nheight_m = 0.2\ndelta_rad = {a}\n" for a in (0.175, -0.175, -0.524, -0.873)
    )
    with pytest.raises(ParameterError, match=r"^sensors=.*the left sector .* has no sensor"):
        load_params(_write(tmp_path, rows))


def test_sensor_layout_without_a_rectangle_edge_is_rejected_by_the_loader() -> None:
    """A layout the region code rejects (the centre has no sensor off the x-axis to bound Eq. 10) fails in params_from_dict."""
    rows = [{"x_m": 0.1, "y_m": 0.0, "height_m": 0.2, "delta_rad": a} for a in (1.2, 0.0, -1.2)]
    with pytest.raises(ParameterError, match="^sensors=.*the centre sector has no sensor on one side"):
        params_from_dict({"sensors": rows})


def test_sector_width_that_empties_a_sector_is_rejected_by_the_loader() -> None:
    """An in-range sector_width_rad that leaves the Table 1 sensors no valid partition fails at load."""
    with pytest.raises(ParameterError, match="^sensors=.*has no sensor"):
        params_from_dict({"sector_width_rad": 0.01})


def test_non_utf8_file_is_one_error(tmp_path: Path) -> None:
    """A parameter file with bytes that are not UTF-8 is a ParameterError naming the file."""
    p = tmp_path / "p.toml"
    p.write_bytes(b"robot_radius_m = 0.3 # caf\xe9\n")
    with pytest.raises(ParameterError, match="^params=.*not UTF-8"):
        load_params(p)


def test_deeply_nested_file_is_one_error(tmp_path: Path) -> None:
    """A TOML array nested 100000 deep is a ParameterError, not a RecursionError."""
    with pytest.raises(ParameterError, match="^params=.*nested too deeply"):
        load_params(_write(tmp_path, "a = " + "[" * 100_000 + "]" * 100_000))


def test_oversized_file_is_one_error(tmp_path: Path) -> None:
    """A parameter file larger than the input bound is refused before it is read."""
    with pytest.raises(ParameterError, match="^params=.*more than the"):
        load_params(_write(tmp_path, "#" * (MAX_BYTES + 1)))


_VALUES = st.recursive(
    st.none() | st.booleans() | st.integers() | st.floats() | st.text(max_size=5),
    lambda inner: st.lists(inner, max_size=3) | st.dictionaries(st.text(max_size=5), inner, max_size=3),
    max_leaves=8,
)


@settings(max_examples=300, deadline=None)
@given(st.sampled_from([*RANGES, "sensors", "unknown"]), _VALUES)
def test_any_value_for_any_key_loads_or_is_one_parameter_error(key: str, value: object) -> None:
    """Any value (NaN, tables, lists, huge numbers) for any key loads or raises one one-line ParameterError."""
    try:
        params_from_dict({key: value})
    except ParameterError as exc:
        assert "\n" not in str(exc)
