"""Controller throughput: scalar compiled tree vs batched numpy, measured side by side.

Prints decisions per second for each form and the batch/scalar ratio for every variant.
Run: python benchmarks/bench_controller.py [--vectors N]
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from nav_impl.controller import compiled
from spec.configs import CONFIGS


def _rate(fn, n: int, repeat: int = 3) -> float:
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return n / best


def main() -> None:
    """Measure and print."""
    ap = argparse.ArgumentParser()
    ap.add_argument("--vectors", type=int, default=200_000)
    args = ap.parse_args()
    print(f"{'variant':10s} {'scalar/s':>12s} {'numpy/s':>12s} {'numpy/scalar':>13s}")
    for name, cfg in CONFIGS.items():
        c = compiled(cfg.variant, cfg.params)
        d = np.random.default_rng(0).uniform(0, cfg.params.range_max_m, (args.vectors, len(cfg.params.sensors)))
        rows = d.tolist()[:50_000]
        scalar = _rate(lambda c=c, rows=rows: [c.scalar(r, float("inf")) for r in rows], len(rows))
        batch = _rate(lambda c=c, d=d: c.batch(d), len(d))
        print(f"{name:10s} {scalar:12.0f} {batch:12.0f} {batch / scalar:13.1f}")


if __name__ == "__main__":
    main()
