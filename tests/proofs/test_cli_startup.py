"""``navproof --help`` and ``--version`` start without the heavy layers, and help shows defaults."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from proofs.cli import main

ROOT = Path(__file__).resolve().parents[2]

#: What a subcommand may import only when it runs: the solvers, the maths, the simulator, rich.
HEAVY = (
    "numpy",
    "sympy",
    "z3",
    "hypothesis",
    "rich",
    "nav_impl",
    "proofs.smt",
    "proofs.symbolic",
    "proofs.fuzz",
    "proofs.report",
)

_PROBE = """
import json, sys
from proofs.cli import main
code = main(sys.argv[1:])
heavy = sorted({name for name in sys.modules for h in HEAVY if name == h or name.startswith(h + ".")})
print(json.dumps({"code": code, "heavy": heavy}), file=sys.stderr)
"""


@pytest.mark.parametrize("flag", ["--help", "--version"])
def test_flag_imports_no_heavy_module(flag: str) -> None:
    """A fresh interpreter answering the flag has imported none of the heavy modules."""
    probe = f"HEAVY = {HEAVY!r}\n{_PROBE}"
    proc = subprocess.run([sys.executable, "-c", probe, flag], cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert json.loads(proc.stderr.strip().splitlines()[-1]) == {"code": 0, "heavy": []}


def test_subcommand_help_shows_defaults(capsys: pytest.CaptureFixture[str]) -> None:
    """A subcommand's help gives each option's default."""
    assert main(["check", "--help"]) == 0
    out = " ".join(capsys.readouterr().out.split())
    assert "(default: reports)" in out and "(default: all)" in out and "(default: 0)" in out


def test_deferred_choices_are_checked(capsys: pytest.CaptureFixture[str]) -> None:
    """A sonar model the simulator does not know is a usage error naming the known ones."""
    assert main(["fuzz", "--sensor", "lidar"]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and "'lidar'" in err and "'ray'" in err
