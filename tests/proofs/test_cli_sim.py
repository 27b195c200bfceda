"""``navproof fuzz``, ``replay`` and ``simulate``: documented outputs, exit codes, one-line errors."""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from proofs.cli import main

KEYS = {"outcome", "time_s", "final_pose", "min_clearance_m"}


def test_fuzz_writes_the_prove_schema(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """A small campaign writes results with kind fuzz, a search verdict and the example count; exit 0 or 1."""
    out = tmp_path / "r.json"
    (tmp_path / "none.toml").write_text("format_version = 2\n")
    code = main(
        [
            "fuzz",
            "--accept",
            str(tmp_path / "none.toml"),
            "--examples",
            "3",
            "--only",
            "SIM-NO-DEADLOCK-RAY",
            "--save",
            str(tmp_path / "cx"),
            "--json",
            str(out),
            "--junit",
            str(tmp_path / "r.xml"),
        ]
    )
    doc = json.loads(out.read_text())
    [ob] = doc["obligations"]
    assert code in (0, 1) and {"navproof_version", "params", "environment"} <= set(doc)
    assert ob["kind"] == "fuzz" and ob["verdict"] in ("refuted", "not_refuted") and ob["details"]["examples"] >= 1
    assert code == (1 if ob["verdict"] == "refuted" else 0)
    ET.parse(tmp_path / "r.xml")
    assert "SIM-NO-DEADLOCK-RAY" in capsys.readouterr().out


def test_fuzz_reports_accepted_findings(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """A refuted campaign that an --accept file covers is listed as ACCEPTED with its reason, as in check."""
    accept = tmp_path / "accept.toml"
    accept.write_text(
        'format_version = 2\n[[accept]]\nid = "SIM-NO-DEADLOCK-RAY"\nvariant = "corrected"\nsonar = "ray"\n'
        'failure = "deadlock"\ndeadlock = "no_progress"\nreason = "tie by design"\n'
    )
    out = tmp_path / "r.json"
    argv = ["fuzz", "--examples", "3", "--only", "SIM-NO-DEADLOCK-RAY", "--save", str(tmp_path / "cx"), "--json", str(out)]
    main([*argv, "--accept", str(accept)])
    [ob] = json.loads(out.read_text())["obligations"]
    text = capsys.readouterr().out
    accepted = "ACCEPTED  SIM-NO-DEADLOCK-RAY (corrected)" in text and "tie by design" in text
    w = ob["witness"] or {}
    assert accepted == (
        ob["verdict"] == "refuted" and w.get("outcome") == "deadlock" and w.get("reason", "").startswith("no progress")
    )


@pytest.mark.parametrize(
    "argv", [["fuzz", "--examples", "0"], ["fuzz", "--sensor", "lidar"], ["fuzz", "--only", "NOTHING*"], ["fuzz", "--seed", "-3"]]
)
def test_fuzz_usage_errors(argv: list[str], capsys: pytest.CaptureFixture[str]) -> None:
    """Bad arguments exit 2 with one line on stderr."""
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("navproof: error:") and "\n" not in err


def test_simulate_paper_json_and_plot(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """simulate paper prints the replay keys and the paper's numbers, and writes an SVG plot."""
    plot = tmp_path / "p.svg"
    assert main(["simulate", "paper", "--json", "--plot", str(plot)]) == 0
    out = json.loads(capsys.readouterr().out)
    assert KEYS <= set(out) and out["paper"]["paper_time_s"] == 72.0
    assert ET.parse(plot).getroot().tag.endswith("svg")


def test_simulate_text_shows_paper_numbers(capsys: pytest.CaptureFixture[str]) -> None:
    """The text report puts 72 s and the paper's final pose beside ours."""
    assert main(["simulate", "paper", "--variant", "printed"]) == 0
    text = capsys.readouterr().out
    assert "paper: 72 s" in text and "(5.466, 3.496, 3.066)" in text


def _saved(tmp_path: Path) -> Path:
    from nav_impl.sim.scenario import Scenario
    from nav_impl.sim.world import Circle, World

    sc = Scenario(World((Circle(1.0, 0.0, 0.03),)), (0.0, 0.0, 0.0), (2.0, 0.0), name="pole")
    path = tmp_path / "pole.json"
    path.write_text(sc.with_expected(sc.run()).dumps("0.1.0"))
    return path


def test_replay_reproduces(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """Replaying a saved scenario reproduces its outcome bit for bit: exit 0 and the documented keys."""
    assert main(["replay", str(_saved(tmp_path)), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert KEYS <= set(out) and out["outcome"] == "collision" and out["bit_for_bit"] is True


def test_replay_detects_a_changed_expectation(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """A file whose expected outcome the run does not reproduce exits 1."""
    path = _saved(tmp_path)
    doc = json.loads(path.read_text())
    doc["expected"]["outcome"] = "reached"
    path.write_text(json.dumps(doc))
    assert main(["replay", str(path)]) == 1
    assert "NOT reproduced" in capsys.readouterr().out


@pytest.mark.parametrize(
    ("text", "field"),
    [
        ("{broken", "not valid JSON"),
        ('{"format": "navproof-scenario", "format_version": 7}', "format_version=7"),
        ('{"format": "navproof-scenario", "format_version": 1, "goal": [1, 1], "world": {"obstacles": []}}', "start=None"),
    ],
)
def test_replay_bad_file_is_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str], text: str, field: str) -> None:
    """A malformed, incomplete or incompatible scenario exits 2 with one line naming the field."""
    path = tmp_path / "bad.json"
    path.write_text(text)
    assert main(["replay", str(path)]) == 2
    err = capsys.readouterr().err.strip()
    assert field in err and "\n" not in err


def test_replay_missing_file(capsys: pytest.CaptureFixture[str]) -> None:
    """A file that does not exist exits 2."""
    assert main(["replay", "/nonexistent/x.json"]) == 2
    assert "cannot read" in capsys.readouterr().err
