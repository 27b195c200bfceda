"""Run the README's tutorial: write its files and run its commands, in order, in a fresh folder.

A file is the fenced block after ``<!-- tutorial:file NAME -->``; a command is the fenced bash
block after ``<!-- tutorial:run -->``. ``navproof`` runs this checkout's CLI (``python -m
proofs.cli``), so the tutorial tests the code beside it, installed or not. Exit 1 on the first
command that fails.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
STEP = re.compile(r"<!-- tutorial:(file (?P<name>\S+)|run) -->\n```\w*\n(?P<body>.*?)```", re.S)


def main() -> int:
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    steps = list(STEP.finditer(text))
    if not steps:
        print("README.md has no tutorial steps", file=sys.stderr)
        return 1
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")])}
    with tempfile.TemporaryDirectory(prefix="navproof-tutorial-") as tmp:
        for step in steps:
            if step["name"]:
                Path(tmp, step["name"]).write_text(step["body"], encoding="utf-8")
                continue
            script = f'navproof() {{ "{sys.executable}" -m proofs.cli "$@"; }}\nset -e\n' + step["body"]
            print(f"== tutorial: {step['body'].strip().splitlines()[0]}", flush=True)
            done = subprocess.run(["bash", "-c", script], cwd=tmp, env=env)
            if done.returncode != 0:
                print(f"== tutorial step failed (exit {done.returncode})", file=sys.stderr)
                return 1
    print("== tutorial: every step ran")
    return 0


if __name__ == "__main__":
    sys.exit(main())
