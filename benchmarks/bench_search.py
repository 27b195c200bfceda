"""Search efficiency: examples until the first counterexample, with and without hypothesis.target.

For each seed, runs the SIM-NO-COLLISION and SIM-NO-DEADLOCK campaigns on one configuration and
sonar model twice, side by side (target phase on and off), and prints the examples each needed
(">N" when it found nothing in N), the least footprint clearance any example reached (how close
the search climbed toward a collision) and the median ratio. Hypothesis starts its target phase
at max_examples / 2, so failures found earlier cannot benefit from it.
With ``--guided N`` each seed that hypothesis does not refute also runs the guided arm (CMA-ES over
the property's planted boxes, ``proofs.fuzz.campaign``) for up to N points, as check does.
Run: PYTHONPATH=. python benchmarks/bench_search.py [--seeds 5] [--examples 100] [--variant corrected] [--sensor ray] [--guided 0]
"""

from __future__ import annotations

import argparse
import statistics

from nav_impl.sim.sonar import SONAR_MODELS
from proofs.fuzz.campaign import PROPERTIES, run_campaign
from proofs.records import FuzzDetails
from proofs.results import Verdict
from spec.configs import CONFIGS


def _examples(
    prop: str, variant: str, sensor: str, examples: int, seed: int, targeting: bool, guided: int
) -> tuple[int | None, float]:
    out = run_campaign(
        prop,
        CONFIGS[variant],
        sensor,
        examples=examples,
        seed=seed,
        budget_s=3600.0,
        save_dir=None,
        targeting=targeting,
        guided=guided,
    )
    assert isinstance(out.details, FuzzDetails), out.message
    return (out.details.examples if out.verdict is Verdict.refuted else None), out.details.min_clearance_m


def main() -> None:
    """Measure and print."""
    ap = argparse.ArgumentParser()
    ap.add_argument("--seeds", type=int, default=5)
    ap.add_argument("--examples", type=int, default=100)
    ap.add_argument("--variant", choices=list(CONFIGS), default="corrected")
    ap.add_argument("--sensor", choices=list(SONAR_MODELS), default="ray")
    ap.add_argument("--guided", type=int, default=0, help="guided-arm points a seed after hypothesis (check uses 2 x examples)")
    args = ap.parse_args()
    print(f"{args.variant} / {args.sensor}: examples to the first counterexample (>{args.examples} = none found)")
    print(f"{'property':18s} {'seed':>4s} {'target on':>10s} {'target off':>11s} {'closest on':>11s} {'closest off':>12s}")
    for prop in PROPERTIES:
        ratios = []
        for seed in range(args.seeds):
            on, c_on = _examples(prop, args.variant, args.sensor, args.examples, seed, True, args.guided)
            off, c_off = _examples(prop, args.variant, args.sensor, args.examples, seed, False, args.guided)
            show = [str(x) if x is not None else f">{args.examples}" for x in (on, off)]
            print(f"{prop:18s} {seed:4d} {show[0]:>10s} {show[1]:>11s} {c_on:11.4f} {c_off:12.4f}")
            ratios.append((off or args.examples + 1) / (on or args.examples + 1))
        print(f"{prop:18s} median off/on ratio {statistics.median(ratios):.2f} (above 1: targeting finds it sooner)")


if __name__ == "__main__":
    main()
