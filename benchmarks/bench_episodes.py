"""Closed-loop throughput: episodes and control ticks per second, and where a tick's time goes.

Runs the paper world and a batch of fuzz-like worlds for each sonar model, and times the three
parts of a control period (sonar scan, compiled supervisor, footprint clearance) side by side on
the same poses, printing each part's share of a tick.
Run: python benchmarks/bench_episodes.py [--worlds N] [--variant corrected]
"""

from __future__ import annotations

import argparse
import time

from hypothesis import HealthCheck, Phase, given, settings
from hypothesis import seed as hseed

from nav_impl.sim.collision import Footprint, clearance
from nav_impl.sim.episode import Loop
from nav_impl.sim.scenario import Scenario
from nav_impl.sim.sonar import SONAR_MODELS, scan
from proofs.fuzz.campaign import scenario_for
from proofs.fuzz.paper import paper_scenario
from proofs.fuzz.worlds import FuzzCase, fuzz_cases
from spec.configs import CONFIGS


def _cases(params, n: int) -> list[FuzzCase]:
    out: list[FuzzCase] = []

    @settings(max_examples=n, database=None, deadline=None, phases=(Phase.generate,), suppress_health_check=list(HealthCheck))
    @hseed(1)
    @given(fuzz_cases(params))
    def draw(case: FuzzCase) -> None:
        out.append(case)

    draw()
    return out


def _episodes(scenarios: list[Scenario]) -> tuple[float, float, int]:
    t0 = time.perf_counter()
    ticks = sum(sc.run().ticks for sc in scenarios)
    dt = time.perf_counter() - t0
    return len(scenarios) / dt, ticks / dt, ticks


def _parts(sc: Scenario, repeat: int = 300) -> tuple[float, float, float]:
    ep = sc.run()
    poses = [tuple(p) for p in ep.poses[: max(1, ep.ticks)]][:repeat]
    loop = Loop(
        sc.controller(), sc.world, Footprint.of(sc.params), sc.sonar, sc.goal, sc.params.period_s, sc.limits.contact_tol_m
    )
    reads = []
    t0 = time.perf_counter()
    for p in poses:
        reads.append(scan(sc.world, p, sc.params, sc.sonar, None).tolist())
    t_scan = time.perf_counter() - t0
    t0 = time.perf_counter()
    for p, d in zip(poses, reads):
        loop.controller.decide_pose(d, p, sc.goal)
    t_decide = time.perf_counter() - t0
    t0 = time.perf_counter()
    for p in poses:
        clearance(sc.world, loop.footprint, p, solid=False)
    t_clear = time.perf_counter() - t0
    n = len(poses)
    return t_scan / n, t_decide / n, t_clear / n


def main() -> None:
    """Measure and print."""
    ap = argparse.ArgumentParser()
    ap.add_argument("--worlds", type=int, default=40)
    ap.add_argument("--variant", choices=list(CONFIGS), default="corrected")
    args = ap.parse_args()
    cfg = CONFIGS[args.variant]
    cases = _cases(cfg.params, args.worlds)
    print(f"{args.variant}: {len(cases)} fuzz worlds, paper world")
    print(
        f"{'sonar':9s} {'world':6s} {'episodes/s':>10s} {'ticks/s':>9s} {'ticks':>7s}   "
        f"{'scan':>6s} {'decide':>6s} {'clear':>6s}  (share of the three parts, paper world)"
    )
    for sensor in SONAR_MODELS:
        fuzz = [scenario_for(c, cfg, sensor, 0) for c in cases]
        paper = paper_scenario(cfg, sensor)
        for label, batch in (("fuzz", fuzz), ("paper", [paper])):
            eps, tps, ticks = _episodes(batch)
            line = f"{sensor:9s} {label:6s} {eps:10.2f} {tps:9.0f} {ticks:7d}"
            if label == "paper":
                s, d, c = _parts(paper)
                tot = s + d + c
                line += f"   {s / tot:6.0%} {d / tot:6.0%} {c / tot:6.0%}  ({tot * 1e6:.0f} us per tick)"
            print(line)


if __name__ == "__main__":
    main()
