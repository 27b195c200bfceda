"""`navproof prove --variant all` timed as a whole process, beside `prove --variant corrected`.

Issue 10's target is the whole prove under 3 minutes on two cores. Each round runs both commands
(interleaved, fresh processes) and the script prints the median wall time of each, their ratio,
and the whole run's ratio to the 180 s target, with the machine's core count and load.
Run: python benchmarks/bench_prove.py [--rounds 3]
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time

TARGET_S = 180.0


def _run(variant: str, out: str) -> float:
    start = time.perf_counter()
    cmd = [sys.executable, "-m", "proofs.cli", "prove", "--variant", variant, "--json", out]
    subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=False)
    return time.perf_counter() - start


def main(argv: list[str] | None = None) -> int:
    """Time the two commands over interleaved rounds and print medians and ratios."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=3)
    args = parser.parse_args(argv)
    times: dict[str, list[float]] = {"all": [], "corrected": []}
    with tempfile.TemporaryDirectory() as tmp:
        for _ in range(args.rounds):
            for variant in times:
                times[variant].append(_run(variant, os.path.join(tmp, f"{variant}.json")))
    med = {v: statistics.median(ts) for v, ts in times.items()}
    print(f"machine: {os.cpu_count()} cores, load {os.getloadavg()[0]:.1f}; {args.rounds} interleaved rounds")
    for v, ts in times.items():
        print(f"  prove --variant {v:<9} median {med[v]:7.1f} s  ({', '.join(f'{t:.1f}' for t in ts)})")
    print(f"all / corrected: {med['all'] / med['corrected']:.2f}x")
    print(f"prove --variant all / 3-minute target: {med['all'] / TARGET_S:.2f}x")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
