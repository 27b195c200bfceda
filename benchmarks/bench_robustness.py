"""Search efficiency of robustness-guided falsification, per planted failure class.

Each class (``proofs.fuzz.planted``) is a wide box of world parameters hiding one way the corrected
controller fails: a pole touched between two beams, a wall end touched at a front corner, a
deadlock inside a U, a stall in Pause inside a passage. The obstacle lies anywhere in the 10 x 10 m
room around the route, so a failure is rare for uniform sampling (0.03-0.7 % of the box). For each seed,
uniform random search, the cross-entropy optimiser (``proofs.fuzz.optimise.cross_entropy``) and
CMA-ES (``cma_es``, at the campaigns' guided-arm population), both guided by the class's robustness
(``proofs.fuzz.planted``), search the same box with the same budget, and optionally
hypothesis with ``target()`` over the same box. Prints the examples each needed to its first
failure (">N": none in N), the medians over seeds and the ratio guided / uniform for each optimiser (target <= 0.2).
Run (from the repository root, so that this tree is imported):
PYTHONPATH=. python benchmarks/bench_robustness.py [--seeds 10] [--first-seed 0] [--budget 3000] [--sensor ray] [--hypothesis]
"""

from __future__ import annotations

import argparse
import math
import statistics
import time

import numpy as np
from hypothesis import HealthCheck, Phase, given, settings, target
from hypothesis import seed as hypothesis_seed
from hypothesis import strategies as st

from proofs.fuzz.campaign import GUIDED_POPULATION
from proofs.fuzz.optimise import Search, cma_es, cross_entropy, uniform_search
from proofs.fuzz.planted import PLANTED, Runner
from proofs.fuzz.seeding import pinned_constants
from spec.configs import CONFIGS

CONFIG = CONFIGS["corrected"]


def _hypothesis_search(runs: Runner, seed: int, budget: int) -> Search:
    box = runs.planted.box
    count, best, hit = [0], [math.inf], [0]

    class Found(Exception):
        pass

    @settings(
        max_examples=budget,
        database=None,
        deadline=None,
        derandomize=False,
        suppress_health_check=list(HealthCheck),
        report_multiple_bugs=False,
        phases=(Phase.generate, Phase.target),
    )
    @hypothesis_seed(seed)
    @given(st.tuples(*(st.floats(lo, hi) for lo, hi in zip(box.low, box.high))))
    def search(x: tuple[float, ...]) -> None:
        if hit[0]:
            raise Found  # hypothesis replays its failing example: fail again without counting it
        if count[0] >= budget:
            return  # hypothesis may run past max_examples: the same budget as the other arms
        count[0] += 1
        r = runs.robustness(np.array(x))
        best[0] = min(best[0], r)
        target(-r, label="robustness")
        if r <= 0.0:
            hit[0] = count[0]
            raise Found

    with pinned_constants():
        try:
            search()
        except Found:
            return Search(hit[0], hit[0], 0.0, ())
    return Search(None, count[0], best[0], ())


def _show(s: Search, budget: int) -> str:
    return str(s.first_failure) if s.first_failure is not None else f">{budget}"


def main() -> None:
    """Measure and print."""
    ap = argparse.ArgumentParser()
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--first-seed", type=int, default=0, help="seeds first-seed .. first-seed + seeds - 1")
    ap.add_argument("--budget", type=int, default=3000, help="examples per search")
    ap.add_argument("--sensor", default="ray")
    ap.add_argument("--hypothesis", action="store_true", help="also hypothesis with target() over the same box")
    ap.add_argument("--only", default="", help="only classes whose name contains this")
    args = ap.parse_args()
    print(f"corrected / {args.sensor}: examples to the first failure, budget {args.budget} (>N: none found)")
    summary = []
    for planted in PLANTED:
        if args.only and args.only not in planted.name:
            continue
        arms: dict[str, list[int]] = {"uniform": [], "cem": [], "cma": [], **({"hypothesis": []} if args.hypothesis else {})}
        misses = dict.fromkeys(arms, 0)
        t0 = time.monotonic()
        for seed in range(args.first_seed, args.first_seed + args.seeds):
            runs = Runner(planted, CONFIG, args.sensor)
            found = {
                "uniform": uniform_search(runs.robustness, planted.box, np.random.default_rng(seed), args.budget),
                "cem": cross_entropy(runs.robustness, planted.box, np.random.default_rng(seed), args.budget),
                "cma": cma_es(
                    runs.robustness, planted.box, np.random.default_rng(seed), args.budget, population=GUIDED_POPULATION
                ),
            }
            if args.hypothesis:
                found["hypothesis"] = _hypothesis_search(runs, seed, args.budget)
            for arm, s in found.items():
                arms[arm].append(s.first_failure if s.first_failure is not None else args.budget + 1)
                misses[arm] += s.first_failure is None
            print(
                f"  {planted.name:28s} seed {seed:2d}  "
                + "  ".join(f"{a} {_show(s, args.budget):>5s}" for a, s in found.items()),
                flush=True,
            )
        med = {a: statistics.median(v) for a, v in arms.items()}
        line = (
            f"{planted.name:28s} median uniform {med['uniform']:6.1f} (misses {misses['uniform']}/{args.seeds})  "
            + "  ".join(
                f"{a} {med[a]:6.1f} (misses {misses[a]}) {a}/uniform {med[a] / med['uniform']:.2f}" for a in ("cem", "cma")
            )
            + (f"  hypothesis+target {med['hypothesis']:6.1f} (misses {misses['hypothesis']})" if args.hypothesis else "")
            + f"  [{time.monotonic() - t0:.0f} s]"
        )
        print(line, flush=True)
        summary.append(line)
    print("\nsummary (medians over seeds; a miss counts as budget + 1; target guided/uniform <= 0.20)")
    print("\n".join(summary))


if __name__ == "__main__":
    main()
