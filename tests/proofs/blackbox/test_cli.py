"""``navproof blackbox``: exit codes, one-line errors and the report's proof and testing sections."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from proofs.cli import main
from tests.proofs.blackbox.conftest import BUGS, EXAMPLE


def _one_line_error(argv: list[str], capsys: pytest.CaptureFixture[str]) -> str:
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("navproof: error:") and "\n" not in err and "Traceback" not in err
    return err


def test_missing_module_exits_2(capsys: pytest.CaptureFixture[str]) -> None:
    """A module that does not exist is exit 2 with one line."""
    assert "not found" in _one_line_error(["blackbox", "no_such_module_xyz:decide"], capsys)


def test_not_callable_exits_2(capsys: pytest.CaptureFixture[str]) -> None:
    """A target that is not callable is exit 2 with one line."""
    assert "not callable" in _one_line_error(["blackbox", "math:pi"], capsys)


def test_wrong_return_exits_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """A function returning a bare number is exit 2 with one line."""
    f = tmp_path / "ctl.py"
    f.write_text("def decide(readings, goal, pose):\n    return 0.0\n")
    assert "not a pair" in _one_line_error(["blackbox", f"{f}:decide"], capsys)


def test_bugged_copy_fails_with_sections(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """A copy with a planted bug exits 1, and the report keeps proof and testing in separate sections."""
    shipped, broken = BUGS["creeping-stop"]
    f = tmp_path / "creeping.py"
    f.write_text(EXAMPLE.read_text().replace(shipped, broken))
    out = tmp_path / "out"
    assert main(["blackbox", f"{f}:decide", "--examples", "20", "--episodes", "0", "--z3-seconds", "5", "--out", str(out)]) == 1
    doc = json.loads((out / "results.json").read_text())
    invalid = next(r for r in doc["obligations"] if r["id"] == "CMD-INVALID-STOP")
    assert invalid["verdict"] == "refuted" and invalid["details"]["evidence"] == "proof" and invalid["witness"]["replayed"]
    md = (out / "blackbox.md").read_text()
    assert md.index("## Proof") < md.index("CMD-INVALID-STOP") < md.index("## Testing")
    assert all(r["verdict"] != "proved" for r in doc["obligations"] if r["details"]["evidence"] == "testing")


def test_json_is_the_shared_results_schema(tmp_path: Path) -> None:
    """``blackbox --json`` writes a results document that validates and reads back as the same records."""
    from proofs.results import RunResults

    shipped, broken = BUGS["creeping-stop"]
    f = tmp_path / "creeping.py"
    f.write_text(EXAMPLE.read_text().replace(shipped, broken))
    args = ["blackbox", f"{f}:decide", "--examples", "20", "--episodes", "0", "--z3-seconds", "5"]
    assert main([*args, "--json", str(tmp_path / "r.json"), "--junit", str(tmp_path / "j.xml")]) == 1
    run = RunResults.from_json(json.loads((tmp_path / "r.json").read_text()))
    assert {r.kind for r in run.results} == {"blackbox"} and any(r.verdict.value == "refuted" for r in run.results)
    assert 'name="CMD-INVALID-STOP' in (tmp_path / "j.xml").read_text()
