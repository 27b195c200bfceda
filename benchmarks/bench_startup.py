"""CLI startup: ``navproof --help`` and ``--version`` beside importing every layer, in one run.

Each command is a fresh interpreter, timed from start to exit; the best of ``--repeat`` runs
counts, and the commands are interleaved so that a change of machine load touches all of them.
Prints the seconds of each and its ratio to importing everything (what every ``--help`` cost
when the subcommands were imported eagerly), and the bare interpreter's for reference.
Run: python benchmarks/bench_startup.py [--repeat N]
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

#: Every layer a subcommand's handler may import: the solvers, the maths, the simulator, the report.
EVERYTHING = (
    "import proofs.cli, proofs.cli.check, proofs.report, proofs.smt, proofs.symbolic, proofs.fuzz, "
    "proofs.render.progress, nav_impl.sim"
)

COMMANDS = {
    "python -c pass": [sys.executable, "-c", "pass"],
    "navproof --help": [sys.executable, "-m", "proofs.cli", "--help"],
    "navproof --version": [sys.executable, "-m", "proofs.cli", "--version"],
    "import everything": [sys.executable, "-c", EVERYTHING],
}


def _seconds(argv: list[str]) -> float:
    t0 = time.perf_counter()
    subprocess.run(argv, cwd=ROOT, check=True, stdout=subprocess.DEVNULL)
    return time.perf_counter() - t0


def main() -> None:
    """Measure and print."""
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=7)
    args = ap.parse_args()
    best = dict.fromkeys(COMMANDS, float("inf"))
    for _ in range(args.repeat):
        for name, argv in COMMANDS.items():
            best[name] = min(best[name], _seconds(argv))
    everything = best["import everything"]
    print(f"{'command':20s} {'best s':>8s} {'/ everything':>13s}")
    for name, s in best.items():
        print(f"{name:20s} {s:8.3f} {s / everything:13.2f}")


if __name__ == "__main__":
    main()
