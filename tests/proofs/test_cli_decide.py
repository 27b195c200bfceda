"""``navproof decide``: documented output for good input, one line and exit 2 for bad input."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from proofs.cli import main

FREE = "4,4,4,4,4,4,4,4"


def _json(capsys: pytest.CaptureFixture[str], *argv: str) -> dict:
    assert main(["decide", *argv, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


@pytest.mark.parametrize("variant", ["printed", "prose", "corrected"])
def test_json_has_documented_keys(capsys: pytest.CaptureFixture[str], variant: str) -> None:
    """The JSON object carries state, D, DL, DC, DR, Dmin, invalid, v and omega."""
    out = _json(capsys, "--variant", variant, "--ranges", FREE)
    assert {"state", "D", "DL", "DC", "DR", "Dmin", "invalid", "v", "omega"} <= set(out)
    assert out["state"] == "Forward" and len(out["D"]) == 8


def test_nan_reading_pauses_and_is_listed(capsys: pytest.CaptureFixture[str]) -> None:
    """A NaN reading gives Pause, a zero command and its index in 'invalid'."""
    out = _json(capsys, "--ranges", "nan,4,4,4,4,4,4,4")
    assert (out["state"], out["invalid"], out["v"], out["omega"]) == ("Pause", [0], 0.0, 0.0)


def test_goal_and_pose_give_bearing(capsys: pytest.CaptureFixture[str]) -> None:
    """A goal to the left of the heading gives a positive bearing and a left-turning command."""
    out = _json(capsys, "--ranges", FREE, "--goal", "5.5,3.5", "--pose", "0,0,0")
    assert out["xi"] > 0 and out["omega"] > 0


def test_text_output(capsys: pytest.CaptureFixture[str]) -> None:
    """Without --json the state and command are printed as text."""
    assert main(["decide", "--ranges", FREE]) == 0
    text = capsys.readouterr().out
    assert "state     Forward" in text and "command" in text


@pytest.mark.parametrize(
    "argv",
    [
        ["--ranges", "1,2,3"],
        ["--ranges", "1,2,3,4,5,6,7,x"],
        ["--variant", "bogus", "--ranges", FREE],
        ["--ranges", FREE, "--goal", "1"],
        ["--ranges", FREE, "--pose", "0,0,0"],
    ],
)
def test_bad_input_is_one_line_exit_2(capsys: pytest.CaptureFixture[str], argv: list[str]) -> None:
    """Wrong counts, non-numbers and unknown variants: exit 2 and exactly one line on stderr."""
    assert main(["decide", *argv]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("navproof: error:")


def test_bad_params_file_is_exit_2(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    """An out-of-range parameter in --params gives exit 2 and the key in the message."""
    p = tmp_path / "p.toml"
    p.write_text("threshold_m = -1\n")
    assert main(["decide", "--ranges", FREE, "--params", str(p)]) == 2
    assert "threshold_m=-1" in capsys.readouterr().err
