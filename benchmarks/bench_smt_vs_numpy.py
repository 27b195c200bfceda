"""z3 proof time per supervisor property beside numpy checking the same property on a grid.

For one configuration, each catalogue property is decided by z3 (``proofs.smt.prove.decide``:
all inputs, both semantics) and checked by the numpy controller (``CompiledTree.batch``, in
chunks) on a grid of sonar vectors: ``levels`` readings per sensor spread over [0, range_max]
(a NaN and an inf among them for the invalid-reading properties), so 10 levels x 8 sensors is
10^8 vectors; rho cycles through 0, the goal tolerance, 2 m and inf. The grid only samples the
inputs (a grid check is no proof); z3 covers every real or double input. SUP-PARAMETRIC's grid
check stays at the configuration's parameters. Prints both times and the ratio numpy / z3.
Run: python benchmarks/bench_smt_vs_numpy.py [--vectors 100000000] [--variant corrected] [--chunk 1000000] [--only ID ...]
"""

from __future__ import annotations

import argparse
import fnmatch
import math
import time
from collections.abc import Callable

import numpy as np

from nav_impl.compile import CompiledTree, compile_tree
from proofs.smt.prove import decide
from spec.configs import CONFIGS
from spec.params import Params
from spec.properties import BY_ID, CATALOGUE, Property
from spec.regions import regions
from spec.rules import Branch, Cond, Leaf, State, Tree, leaves
from spec.supervisor import quantities, supervisor_tree


def _radices(vectors: int, n: int) -> list[int]:
    """Readings per sensor so that the grid has about ``vectors`` points (10^8 -> 10 each for 8 sensors)."""
    base = max(2, math.floor(vectors ** (1 / n) + 1e-9))
    out = [base] * n
    for j in range(n):
        if math.prod(out) // base * (base + 1) <= vectors:
            out[j] = base + 1
    return out


def _levels(params: Params, k: int, invalid: bool) -> np.ndarray:
    lv = np.linspace(0.0, params.range_max_m, k)
    if invalid and k >= 4:
        lv[1], lv[-2] = math.nan, math.inf
    return lv


class Grid:
    """The grid's vectors, produced chunk by chunk from their mixed-radix index."""

    def __init__(self, params: Params, vectors: int, invalid: bool) -> None:
        n = len(params.sensors)
        self.radices = _radices(vectors, n)
        self.size = math.prod(self.radices)
        self.levels = [_levels(params, r, invalid) for r in self.radices]
        self.strides = [math.prod(self.radices[j + 1 :]) for j in range(n)]
        self.rhos = np.array([0.0, params.goal_tol_m, 2.0, math.inf])

    def chunks(self, size: int):
        """(d[B, N], rho[B]) for consecutive index ranges."""
        for start in range(0, self.size, size):
            idx = np.arange(start, min(start + size, self.size), dtype=np.int64)
            d = np.stack([lv[(idx // s) % r] for lv, s, r in zip(self.levels, self.strides, self.radices)], axis=1)
            yield d, self.rhos[idx % len(self.rhos)]


def _premise(cond: Cond, params: Params) -> CompiledTree:
    return compile_tree(Branch(cond, Leaf(State.Forward), Leaf(State.Pause)), params)


Check = Callable[[np.ndarray, np.ndarray], int]


def _grid_check(prop: Property, tree: Tree, c: CompiledTree, params: Params) -> tuple[Check, Callable[[], str]]:
    """A per-chunk counter of what the property forbids (or seeks), and the final remark."""
    q, n = quantities(regions(params)), len(params.sensors)
    hits: set[int] = set()
    if prop.kind in ("never", "parametric"):
        claims = [cl for pid in (prop.lifts or (prop.id,)) for cl in BY_ID[pid].claims(q, n)]
        premises = [(_premise(cl.when, params), np.array([s.code for s in cl.states])) for cl in claims]

        def count(d: np.ndarray, rho: np.ndarray) -> int:
            s = c.batch_states(d, rho)
            return sum(int(np.sum((p.batch(d, rho) == 0) & np.isin(s, codes))) for p, codes in premises)

        return count, lambda: "violations"
    if prop.kind == "total":
        return lambda d, rho: int(np.sum(c.batch_states(d, rho) == State.NoRule.code)), lambda: "NoRule"
    if prop.kind == "mirror":
        swap = np.array([State.from_code(i).mirrored.code for i in range(len(State))])
        return (
            lambda d, rho: int(np.sum(swap[c.batch_states(d, rho)] != c.batch_states(d[:, ::-1], rho))),
            lambda: "mirror breaks",
        )
    if prop.kind == "reach":
        assert prop.state is not None
        return lambda d, rho: int(np.sum(c.batch_states(d, rho) == prop.state.code)), lambda: "hits"

    def cover(d: np.ndarray, rho: np.ndarray) -> int:
        hits.update(np.unique(c.batch(d, rho)).tolist())
        return 0

    return cover, lambda: f"{len(hits)}/{len(leaves(tree))} leaves hit"


def main() -> None:
    """Measure and print."""
    ap = argparse.ArgumentParser()
    ap.add_argument("--vectors", type=float, default=1e8)
    ap.add_argument("--variant", choices=list(CONFIGS), default="corrected")
    ap.add_argument("--chunk", type=int, default=1_000_000)
    ap.add_argument("--budget", type=float, default=120.0, help="z3 seconds per property")
    ap.add_argument("--only", nargs="+", default=[], metavar="PATTERN", help="property id patterns")
    args = ap.parse_args()
    cfg = CONFIGS[args.variant]
    params = cfg.params
    tree = supervisor_tree(cfg.variant, params)
    c = compile_tree(tree, params)
    grids = {inv: Grid(params, int(args.vectors), inv) for inv in (False, True)}
    print(
        f"{cfg.name}: z3 (every input) vs numpy CompiledTree.batch on a grid of {grids[False].size:,} vectors "
        f"({'x'.join(map(str, grids[False].radices))}), chunks of {args.chunk:,}"
    )
    print(f"{'property':25s} {'z3 verdict':>10s} {'z3 s':>8s} {'numpy s':>9s} {'numpy/z3':>9s}  grid result")
    tz, tn = 0.0, 0.0
    for prop in CATALOGUE:
        if args.only and not any(fnmatch.fnmatchcase(prop.id, p) for p in args.only):
            continue
        t0 = time.perf_counter()
        out = decide(prop, tree, params, args.budget)
        z = time.perf_counter() - t0
        grid = grids[prop.domain != "sonar"]
        count, remark = _grid_check(prop, tree, c, params)
        t0 = time.perf_counter()
        with np.errstate(over="ignore", invalid="ignore"):
            found = sum(count(d, rho) for d, rho in grid.chunks(args.chunk))
        t = time.perf_counter() - t0
        tz, tn = tz + z, tn + t
        print(f"{prop.id:25s} {out.verdict.value:>10s} {z:8.2f} {t:9.1f} {t / z:9.0f}  {found:,} {remark()}", flush=True)
    print(f"{'total':25s} {'':>10s} {tz:8.2f} {tn:9.1f} {tn / tz:9.0f}")


if __name__ == "__main__":
    main()
