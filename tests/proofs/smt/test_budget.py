"""Budgets and exit codes: a timeout is unknown (never proved), and roles decide the exit code."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest

from proofs.cli import main


def _run(tmp_path: Path, *args: str) -> tuple[int, list[dict[str, Any]]]:
    out = tmp_path / "results.json"
    code = main(["prove", *args, "--json", str(out)])
    return code, json.loads(out.read_text())["obligations"]


def test_tiny_timeout_is_unknown_never_proved(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """With a 0.1 ms budget every SMT obligation is unknown, none proved, and the run fails."""
    code, obs = _run(tmp_path, "--only", "SUP-*", "--timeout", "0.0001")
    capsys.readouterr()
    assert code == 1 and obs and {o["verdict"] for o in obs} == {"unknown"}


def test_corrected_requirements_pass(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """``--variant corrected`` proves every SMT requirement and exits 0."""
    code, obs = _run(tmp_path, "--only", "SUP-MIRROR", "SUP-NO-TURN-INTO-BLOCKED")
    capsys.readouterr()
    assert code == 0 and all(o["role"] == "requirement" and o["verdict"] == "proved" for o in obs)


def test_printed_alone_is_held_to_its_requirements(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """``--variant printed`` alone makes its refuted mirror property a failing requirement: exit 1."""
    code, obs = _run(tmp_path, "--variant", "printed", "--only", "SUP-MIRROR")
    capsys.readouterr()
    assert code == 1 and obs[0]["role"] == "requirement" and obs[0]["verdict"] == "refuted"


def test_paper_variants_are_audits_beside_corrected(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """With ``--variant all`` the paper's refutations are audits and the run passes on corrected's proofs."""
    code, obs = _run(tmp_path, "--variant", "all", "--only", "SUP-MIRROR")
    text = capsys.readouterr().out
    assert code == 0 and {(o["variant"], o["role"], o["verdict"]) for o in obs} == {
        ("printed", "audit", "refuted"),
        ("prose", "audit", "refuted"),
        ("corrected", "requirement", "proved"),
        ("corrected-stateful", "requirement", "proved"),
        ("corrected-dsred", "audit", "proved"),
        ("corrected-stateful-dsred", "audit", "proved"),
    }
    assert "verdict matrix" in text and all(
        isinstance(x, float) for o in obs if o["witness"] for x in o["witness"]["inputs"]["ranges_m"]
    )
