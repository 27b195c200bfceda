"""`navproof prove --variant all` timed as a whole process, beside the same command at a baseline revision.

Issue 10's target is the whole prove under 3 minutes on two cores. Each round runs the command
in this tree and in a copy of the baseline revision (``git archive``, so the repository is not
touched), interleaved in fresh processes, and the script prints the median wall time and CPU
time (user + system of the process and its lanes) of each, their ratios, and this tree's ratio
to the 180 s target, with the machine's core count and load. Under load, wall times stretch and
a budget-bound proof ends ``unknown`` sooner; CPU times do not stretch, so both are printed.
Run: python benchmarks/bench_prove.py [--rounds 3] [--baseline f819350]
"""

from __future__ import annotations

import argparse
import os
import resource
import statistics
import subprocess
import sys
import tarfile
import tempfile
import time
from io import BytesIO
from pathlib import Path

TARGET_S = 180.0
ROOT = Path(__file__).resolve().parent.parent


def _children_cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def _run(tree: Path, out: str) -> tuple[float, float]:
    """(wall s, CPU s) of one ``prove --variant all`` run in ``tree``."""
    cpu, start = _children_cpu(), time.perf_counter()
    cmd = [sys.executable, "-m", "proofs.cli", "prove", "--variant", "all", "--json", out]
    env = {**os.environ, "PYTHONPATH": str(tree)}
    subprocess.run(cmd, cwd=tree, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=False)
    return time.perf_counter() - start, _children_cpu() - cpu


def _export(rev: str, into: Path) -> Path:
    """The files of ``rev`` unpacked under ``into``."""
    data = subprocess.run(["git", "archive", "--format=tar", rev], cwd=ROOT, capture_output=True, check=True).stdout
    with tarfile.open(fileobj=BytesIO(data)) as tar:
        tar.extractall(into, filter="data")
    return into


def main(argv: list[str] | None = None) -> int:
    """Time both trees over interleaved rounds and print medians and ratios."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument(
        "--baseline", default="f819350", help="git revision to compare with (default: before issue 10's speed-up)"
    )
    args = parser.parse_args(argv)
    runs: dict[str, list[tuple[float, float]]] = {"this tree": [], f"baseline {args.baseline}": []}
    with tempfile.TemporaryDirectory() as tmp:
        trees = {"this tree": ROOT, f"baseline {args.baseline}": _export(args.baseline, Path(tmp) / "baseline")}
        for _ in range(args.rounds):
            for name, tree in trees.items():
                runs[name].append(_run(tree, os.path.join(tmp, "results.json")))
    wall = {n: statistics.median(w for w, _ in rs) for n, rs in runs.items()}
    cpu = {n: statistics.median(c for _, c in rs) for n, rs in runs.items()}
    print(f"machine: {os.cpu_count()} cores, load {os.getloadavg()[0]:.1f}; {args.rounds} interleaved rounds")
    for n, rs in runs.items():
        each = ", ".join(f"{w:.1f}" for w, _ in rs)
        print(f"  prove --variant all, {n:<18} median wall {wall[n]:7.1f} s ({each}), CPU {cpu[n]:7.1f} s")
    this, base = "this tree", f"baseline {args.baseline}"
    print(f"this tree / baseline: wall {wall[this] / wall[base]:.2f}x, CPU {cpu[this] / cpu[base]:.2f}x")
    two_cores = cpu[this] / 2 / TARGET_S
    print(f"prove --variant all / 3-minute target: {wall[this] / TARGET_S:.2f}x wall, {two_cores:.2f}x CPU over two cores")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
