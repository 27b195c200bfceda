"""The public API and check --controller on a user's controller: the shipped 360 degree ring example."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

import navproof
from proofs.cli import main
from spec.errors import InputError
from spec.params import CORRECTED, load_params
from spec.supervisor import variant_tree

RING = Path(navproof.__file__).with_name("examples") / "ring360"


def test_load_controller_registers_the_tree_by_name() -> None:
    """A loaded controller file is a variant by its name: its tree builds for the 16-sonar ring."""
    ctl = navproof.load_controller(RING / "tree.toml")
    params = load_params(RING / "robot.toml", CORRECTED)
    assert ctl.name == "ring360" and variant_tree("ring360", params) == ctl.tree(params)


def test_ring_tree_reads_the_rear_sonars() -> None:
    """The ring tree's pause minimum Dmin is over all 16 sonars, the rear ones included (they watch backing up)."""
    params = load_params(RING / "robot.toml", CORRECTED)
    tree = repr(navproof.load_controller(RING / "tree.toml").tree(params))
    every = ", ".join(f"Dist(index={i})" for i in range(16))
    assert f"Named(name='Dmin', expr=Min(args=({every})))" in tree


def test_simulate_runs_the_user_controller_in_the_paper_world() -> None:
    """navproof.simulate runs one episode of the ring controller on the ring robot and names its outcome."""
    episode = navproof.simulate(navproof.load_controller(RING / "tree.toml"), RING / "robot.toml")
    assert episode.outcome in ("goal", "collision", "deadlock", "timeout")


def test_controller_of_an_unusable_array_fails_before_work() -> None:
    """A robot whose array leaves a region of the file empty is one InputError naming the quantity."""
    ctl = navproof.load_controller(RING / "tree.toml")
    front_only = CORRECTED  # Table 1: no sensor in the rear arc DB reads
    with pytest.raises(InputError, match=r"tree\.toml: quantities\.DB\.region: no sensor"):
        navproof.prove(ctl, front_only)


def test_check_refuses_a_malformed_controller_with_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """check --controller on a tree with an unknown quantity exits 2 with one line naming the path in the file."""
    bad = tmp_path / "tree.toml"
    bad.write_text(
        'format = "navproof-tree"\nversion = 1\nname = "bad"\n'
        '[rules]\nif = { lt = ["Dx", 1] }\nthen = "Pause"\nelse = "Forward"\n'
    )
    assert main(["check", "--fast", "--controller", str(bad), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == ["navproof: error: tree.toml: rules.if.lt[0]: unknown quantity 'Dx'"]


@pytest.mark.slow
def test_check_controller_runs_the_ring_and_writes_the_report(tmp_path: Path) -> None:
    """check --controller on the ring example writes results for the user's configuration only."""
    out = tmp_path / "out"
    argv = ["check", "--fast", "--controller", str(RING / "tree.toml"), "--params", str(RING / "robot.toml")]
    main([*argv, "--out", str(out), "--only", "SUP-TOTAL", "SUP-PAUSE-ZONE", "--jobs", "1"])
    doc = json.loads((out / "results.json").read_text())
    assert {(r["id"], r["variant"], r["verdict"]) for r in doc["obligations"]} == {
        ("SUP-TOTAL", "ring360", "proved"),
        ("SUP-PAUSE-ZONE", "ring360", "proved"),
    }
    assert (out / "report.html").exists()


def test_falsify_monitors_a_properties_file_on_every_tick() -> None:
    """navproof.falsify with the ring's props.toml runs its never properties as closed-loop campaigns."""
    ctl = navproof.load_controller(RING / "tree.toml")
    run = navproof.falsify(ctl, RING / "robot.toml", examples=3, properties=RING / "props.toml", only=["RING-*-SIM-RAY"])
    assert sorted(r.id for r in run.results) == ["RING-REAR-ARC-ZONE-SIM-RAY", "RING-REAR-ZONE-SIM-RAY"]
    assert all(r.verdict.value in ("not_refuted", "refuted") and r.kind == "fuzz" for r in run.results)
