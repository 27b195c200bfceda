"""``navproof check --blackbox``: a black box's obligations run inside check and land in its outputs."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from proofs.cli import main


def _check(tmp_path: Path, body: str) -> tuple[int, dict]:
    f = tmp_path / "ctl.py"
    f.write_text(f"def decide(readings, goal, pose):\n    return {body}\n")
    out = tmp_path / "out"
    code = main(["check", "--fast", "--blackbox", f"{f}:decide", "--only", "CMD-INVALID-STOP", "--out", str(out), "--jobs", "1"])
    return code, json.loads((out / "results.json").read_text())


def test_a_stopped_controller_passes(tmp_path: Path) -> None:
    """A function that always stops proves CMD-INVALID-STOP as a black-box requirement: exit 0."""
    code, doc = _check(tmp_path, "0.0, 0.0")
    (r,) = doc["obligations"]
    assert code == 0 and (r["kind"], r["verdict"], r["details"]["evidence"]) == ("blackbox", "proved", "proof")


def test_a_creeping_controller_fails(tmp_path: Path) -> None:
    """A function that creeps forward on an invalid reading is refuted with a replayed witness: exit 1."""
    code, doc = _check(tmp_path, "0.1, 0.0")
    (r,) = doc["obligations"]
    assert code == 1 and r["verdict"] == "refuted" and r["witness"]["replayed"]


def test_the_report_has_the_section(tmp_path: Path) -> None:
    """The report of a black-box check holds the black-box section."""
    _check(tmp_path, "0.0, 0.0")
    assert "## Black-box controller" in (tmp_path / "out" / "report.md").read_text()


def test_blackbox_with_a_controller_file_exits_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """--blackbox with --controller is a usage error in one line."""
    assert main(["check", "--blackbox", "math:hypot", "--controller", "x.toml", "--out", str(tmp_path / "o")]) == 2
    assert "drop --controller" in capsys.readouterr().err
