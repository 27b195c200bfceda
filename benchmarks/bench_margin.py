"""The margin search measured: each refuted supervisor property decided without it and with it.

For every cell of the property x variant matrix that z3 refutes with a sonar vector, ``decide``
runs twice in one process: with the margin search off (``proofs.smt.margin.BUDGET_S`` = 0, so the
first witness z3 gives is reported, as before the search existed) and on. It prints each run's
time, the ratio, and the witness's exact and double margins to the nearest threshold of the tree
(knife-edge below 1 mm), so the table shows what the search costs and what it buys. The CPU
time of the whole ``prove --variant all`` is printed last, beside the sum of the search's cost.
Run: python benchmarks/bench_margin.py [--prove]
"""

from __future__ import annotations

import argparse
import resource
import subprocess
import sys
import time

from proofs.records import SmtWitness
from proofs.smt import margin
from proofs.smt.prove import decide
from spec.configs import CONFIGS
from spec.properties import CATALOGUE
from spec.supervisor import supervisor_tree

BUDGET_S = 60.0


def _cell(pid: str, variant: str, search_s: float) -> tuple[float, str]:
    cfg = CONFIGS[variant]
    prop = next(p for p in CATALOGUE if p.id == pid)
    saved, margin.BUDGET_S = margin.BUDGET_S, search_s
    try:
        start = time.perf_counter()
        out = decide(prop, supervisor_tree(cfg.variant, cfg.params), cfg.params, BUDGET_S)
        took = time.perf_counter() - start
    finally:
        margin.BUDGET_S = saved
    w = out.witness
    if not isinstance(w, SmtWitness) or w.margin is None:
        return took, out.verdict.value
    m = w.margin
    return took, f"{m.exact_m * 100:7.3f} cm (double {m.double_m * 100:7.3f} cm){' KNIFE-EDGE' if m.knife_edge else ''}"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--prove", action="store_true", help="also time `prove --variant all` (CPU seconds)")
    args = ap.parse_args()
    cells = [
        ("SUP-NO-TURN-INTO-BLOCKED", "printed"),
        ("SUP-TURN-OPEN-SIDE", "printed"),
        ("SUP-MIRROR", "printed"),
        ("SUP-PARAMETRIC", "printed"),
        ("SUP-TOTAL", "prose"),
        ("SUP-MIRROR", "prose"),
        ("SUP-PARAMETRIC", "prose"),
    ]
    print(f"{'property':26} {'variant':8} {'off s':>6} {'on s':>6} {'on/off':>6}  margin off -> margin on")
    extra = 0.0
    for pid, variant in cells:
        _cell(pid, variant, 0.0)  # warm-up: compiled controllers and constants are cached per process
        t0, m0 = _cell(pid, variant, 0.0)
        t1, m1 = _cell(pid, variant, margin.BUDGET_S)
        extra += t1 - t0
        print(f"{pid:26} {variant:8} {t0:6.2f} {t1:6.2f} {t1 / t0:6.2f}  {m0} -> {m1}")
    print(f"margin search: {extra:.1f} s in all")
    if args.prove:
        start = time.perf_counter()
        subprocess.run([sys.executable, "-m", "proofs.cli", "prove", "--variant", "all"], capture_output=True, check=False)
        cpu = resource.getrusage(resource.RUSAGE_CHILDREN)
        print(f"prove --variant all: {time.perf_counter() - start:.1f} s wall, {cpu.ru_utime + cpu.ru_stime:.1f} s CPU")


if __name__ == "__main__":
    main()
