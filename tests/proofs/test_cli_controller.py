"""``--controller FILE`` across subcommands, and replaying a user controller's scenario in a new process."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from proofs.cli import main

ROOT = Path(__file__).resolve().parents[2]

TREE = """\
format = "navproof-tree"
version = 1
name = "straight-on"
description = "Forward unless the security zone or the goal says stop."

[quantities]
nearest = { region = [-180, 180] }
zone = { expr = { add = ["robot_radius_m", "security_distance_m"] } }

[rules]
if = { or = [{ lt = ["nearest", "zone"] }, { not = { gt = ["rho", "goal_tol_m"] } }] }
then = "Pause"
else = "Forward"
"""


@pytest.fixture
def tree(tmp_path: Path) -> Path:
    """The controller file, written in a fresh folder."""
    p = tmp_path / "tree.toml"
    p.write_text(TREE, encoding="utf-8")
    return p


def _saved_scenario(tree: Path, out: Path) -> Path:
    """A scenario of the controller (a pole straight ahead, hence a collision or a pause), with what it did."""
    from nav_impl.sim.scenario import Scenario
    from nav_impl.sim.world import Circle, World
    from proofs.run.selection import select_controller

    cfg = select_controller(str(tree), None)[0].config
    sc = Scenario(World((Circle(1.5, 0.0, 0.1),)), (0.0, 0.0, 0.0), (3.0, 0.0), cfg.variant, cfg.law, cfg.policy, cfg.params)
    out.write_text(sc.with_expected(sc.run()).dumps("test"), encoding="utf-8")
    return out


def _replay(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "proofs.cli", "replay", *args], cwd=ROOT, capture_output=True, text=True)


def test_replay_in_a_new_process_reloads_the_recorded_controller(tree: Path, tmp_path: Path) -> None:
    """A new process replays a user controller's scenario bit for bit from the file the scenario names."""
    done = _replay(str(_saved_scenario(tree, tmp_path / "sc.json")))
    assert done.returncode == 0, done.stderr
    assert "reproduced, bit for bit" in done.stdout


def test_replay_refuses_a_controller_changed_since_saving(tree: Path, tmp_path: Path) -> None:
    """Editing the controller file after saving makes replay an input error naming the recorded hash."""
    sc = _saved_scenario(tree, tmp_path / "sc.json")
    tree.write_text(TREE.replace("Forward unless", "Forward, unless"), encoding="utf-8")
    done = _replay(str(sc))
    assert done.returncode == 2
    assert done.stderr.startswith("navproof: error: controller.sha256=") and done.stderr.count("\n") == 1


def test_replay_takes_a_moved_controller_with_the_same_text(tree: Path, tmp_path: Path) -> None:
    """``replay --controller`` reproduces the scenario from a copy of the file elsewhere."""
    sc = _saved_scenario(tree, tmp_path / "sc.json")
    moved = tmp_path / "moved.toml"
    moved.write_text(tree.read_text(encoding="utf-8"), encoding="utf-8")
    tree.unlink()
    done = _replay("--controller", str(moved), str(sc))
    assert done.returncode == 0, done.stderr


@pytest.mark.parametrize("command", ["decide", "prove", "fuzz", "campaign", "simulate"])
def test_variant_and_controller_together_are_a_usage_error(command: str, tree: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """Naming both --variant and --controller exits 2 with one line."""
    extra = {"decide": ["--ranges", "1,1,1,1,1,1,1,1"], "campaign": ["-n", "1"], "simulate": ["paper"]}.get(command, [])
    assert main([command, *extra, "--variant", "prose", "--controller", str(tree)]) == 2
    assert "not allowed with argument" in capsys.readouterr().err


def test_decide_runs_the_controller_file(tree: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """``decide --controller`` decides with the file's tree: free space ahead and a goal far away is Forward."""
    assert main(["decide", "--controller", str(tree), "--ranges", "3,3,3,3,3,3,3,3", "--goal", "5,0", "--json"]) == 0
    out = capsys.readouterr().out
    assert '"variant": "straight-on"' in out and '"state": "Forward"' in out


def test_prove_runs_the_controller_file(tree: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """``prove --controller`` proves the file's tree: its pause rule gives SUP-PAUSE-GOAL."""
    assert main(["prove", "--controller", str(tree), "--only", "SUP-PAUSE-GOAL"]) == 0
    assert "straight-on" in capsys.readouterr().out
