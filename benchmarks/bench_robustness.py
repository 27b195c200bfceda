"""Search efficiency of robustness-guided falsification, per planted failure class.

Each class is a box of world parameters (``proofs.fuzz.optimise.Box``) around one way the
corrected controller fails: a thin pole between two beams, a wall end at a front corner, a U-trap
with the goal behind it, a Pause trap (a passage narrower than the security zone). For each seed,
uniform random search and the cross-entropy optimiser (``proofs.fuzz.optimise.cross_entropy``,
guided by ``proofs.fuzz.robustness``) search the same box with the same budget, and optionally
hypothesis with ``target()`` over the same box. Prints the examples each needed to its first
failure (">N": none in N), the medians over seeds and the ratio guided / uniform (target <= 0.2).
Run: python benchmarks/bench_robustness.py [--seeds 10] [--budget 120] [--sensor ray] [--hypothesis]
"""

from __future__ import annotations

import argparse
import math
import statistics
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from hypothesis import HealthCheck, Phase, given, settings, target
from hypothesis import seed as hypothesis_seed
from hypothesis import strategies as st

from nav_impl.controller import Controller
from nav_impl.geometry import Array
from nav_impl.sim.collision import Footprint, clearance
from nav_impl.sim.deadlock import Limits
from nav_impl.sim.episode import Episode, run_episode
from nav_impl.sim.reachability import reachable
from nav_impl.sim.sonar import sonar_model
from nav_impl.sim.world import Circle, Obstacle, Segment, World
from proofs.fuzz.optimise import Box, Search, cross_entropy, uniform_search
from proofs.fuzz.robustness import FAR_M, collision_robustness, deadlock_robustness
from proofs.fuzz.seeding import pinned_constants
from spec.configs import CONFIGS
from spec.derived import zone_m

CONFIG = CONFIGS["corrected"]
LIMITS = Limits(time_limit_s=40.0, stall_s=3.0, progress_window_s=10.0, progress_m=0.05)
FOOTPRINT = Footprint.of(CONFIG.params)


@dataclass(frozen=True)
class Planted:
    """A failure class: its box, the task a point makes, what counts as the failure."""

    name: str
    box: Box
    task: Callable[[Array], tuple[list[Obstacle], float, tuple[float, float]]]  # obstacles, heading, goal
    failure: str  # collision, deadlock or pause (a stall in Pause)


def _pole(x: Array) -> tuple[list[Obstacle], float, tuple[float, float]]:
    d, b, r = x
    return [Circle(d * math.cos(b), d * math.sin(b), r)], 0.0, (3.5, 0.0)


def _wall_end(x: Array) -> tuple[list[Obstacle], float, tuple[float, float]]:
    ex, ey, a, length = x
    return [Segment(ex, ey, ex + length * math.cos(a), ey + length * math.sin(a))], 0.0, (3.5, 0.0)


def _u_trap(x: Array) -> tuple[list[Obstacle], float, tuple[float, float]]:
    ux, depth, width, yc, heading = x
    top, bot, back = yc + width / 2, yc - width / 2, ux + depth
    walls: list[Obstacle] = [Segment(ux, top, back, top), Segment(back, top, back, bot), Segment(back, bot, ux, bot)]
    return walls, heading, (back + 0.8, 0.0)


def _pause_trap(x: Array) -> tuple[list[Obstacle], float, tuple[float, float]]:
    width, offset, sx, length, heading = x
    half = width / 2
    walls: list[Obstacle] = [
        Segment(sx, offset + half, sx + length, offset + half),
        Segment(sx, offset - half, sx + length, offset - half),
    ]
    return walls, heading, (sx + length + 1.0, 0.0)


PLANTED = (
    Planted(
        "pole between beams", Box(("d_m", "bearing_rad", "radius_m"), (0.6, -0.5, 0.005), (3.0, 0.5, 0.25)), _pole, "collision"
    ),
    Planted(
        "wall end at a front corner",
        Box(("x_m", "y_m", "angle_rad", "length_m"), (0.6, -1.0, -math.pi, 0.2), (3.0, 1.0, math.pi, 1.5)),
        _wall_end,
        "collision",
    ),
    Planted(
        "U-trap",
        Box(("x_m", "depth_m", "width_m", "yc_m", "heading_rad"), (0.8, 0.2, 0.5, -2.5, -1.5), (2.5, 1.5, 2.2, 2.5, 1.5)),
        _u_trap,
        "deadlock",
    ),
    Planted(
        "Pause trap",
        Box(("width_m", "offset_m", "x_m", "length_m", "heading_rad"), (0.5, -1.5, 0.5, 0.3, -1.0), (4.0, 1.5, 2.5, 2.0, 1.0)),
        _pause_trap,
        "pause",
    ),
)


class Runs:
    """Runs the episode of a point of a planted class and scores it; counts the episodes."""

    def __init__(self, planted: Planted, sensor: str) -> None:
        self.planted = planted
        self.controller = Controller(CONFIG.variant, CONFIG.params, law=CONFIG.law, policy_name=CONFIG.policy)
        self.sonar = sonar_model(sensor)
        self.episodes = 0

    def episode(self, x: Array) -> tuple[Episode | None, World, tuple[float, float]]:
        obstacles, heading, goal = self.planted.task(np.asarray(x, dtype=float))
        world = World(tuple(obstacles))
        start = (0.0, 0.0, float(heading))
        if clearance(world, FOOTPRINT, start)[0] <= 0.02 or float(world.distance_to_points(*goal)) <= FOOTPRINT.reach_m + 0.05:
            return None, world, goal  # not a valid task: it counts as an example, never as a failure
        self.episodes += 1
        return run_episode(self.controller, world, start, goal, self.sonar, limits=LIMITS), world, goal

    def robustness(self, x: Array) -> float:
        """At most 0 exactly when the point's episode shows the class's failure."""
        ep, world, goal = self.episode(x)
        if ep is None:
            return FAR_M
        kind = self.planted.failure
        if kind == "collision":
            return collision_robustness(ep)
        value = max(deadlock_robustness(ep, goal, LIMITS.progress_window_s), 1e-9)  # > 0 unless it fails below
        if ep.outcome != "deadlock" or not reachable(world, (0.0, 0.0), goal, zone_m(CONFIG.params)):
            return value
        if kind == "deadlock" or (ep.reason.startswith("stall") and ep.states[-1] == "Pause"):
            return 0.0
        return value


def _hypothesis_search(runs: Runs, seed: int, budget: int) -> Search:
    box = runs.planted.box
    count, best = [0], [math.inf]

    class Found(Exception):
        pass

    @settings(
        max_examples=budget,
        database=None,
        deadline=None,
        derandomize=False,
        suppress_health_check=list(HealthCheck),
        phases=(Phase.generate, Phase.target),
    )
    @hypothesis_seed(seed)
    @given(st.tuples(*(st.floats(lo, hi) for lo, hi in zip(box.low, box.high))))
    def search(x: tuple[float, ...]) -> None:
        count[0] += 1
        r = runs.robustness(np.array(x))
        best[0] = min(best[0], r)
        target(-r, label="robustness")
        if r <= 0.0:
            raise Found

    with pinned_constants():
        try:
            search()
        except Found:
            return Search(count[0], count[0], 0.0, ())
    return Search(None, count[0], best[0], ())


def _show(s: Search, budget: int) -> str:
    return str(s.first_failure) if s.first_failure is not None else f">{budget}"


def main() -> None:
    """Measure and print."""
    ap = argparse.ArgumentParser()
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--budget", type=int, default=120, help="examples per search")
    ap.add_argument("--sensor", default="ray")
    ap.add_argument("--hypothesis", action="store_true", help="also hypothesis with target() over the same box")
    ap.add_argument("--only", default="", help="only classes whose name contains this")
    args = ap.parse_args()
    print(f"corrected / {args.sensor}: examples to the first failure, budget {args.budget} (>N: none found)")
    summary = []
    for planted in PLANTED:
        if args.only and args.only not in planted.name:
            continue
        arms: dict[str, list[int]] = {"uniform": [], "cem": [], **({"hypothesis": []} if args.hypothesis else {})}
        misses = dict.fromkeys(arms, 0)
        t0 = time.monotonic()
        for seed in range(args.seeds):
            runs = Runs(planted, args.sensor)
            found = {
                "uniform": uniform_search(runs.robustness, planted.box, np.random.default_rng(seed), args.budget),
                "cem": cross_entropy(runs.robustness, planted.box, np.random.default_rng(seed), args.budget),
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
        ratio = med["cem"] / med["uniform"]
        line = (
            f"{planted.name:28s} median uniform {med['uniform']:6.1f} (misses {misses['uniform']}/{args.seeds})  "
            f"cem {med['cem']:6.1f} (misses {misses['cem']}/{args.seeds})  cem/uniform {ratio:.2f}"
            + (f"  hypothesis+target {med['hypothesis']:6.1f} (misses {misses['hypothesis']})" if args.hypothesis else "")
            + f"  [{time.monotonic() - t0:.0f} s]"
        )
        print(line, flush=True)
        summary.append(line)
    print("\nsummary (medians over seeds; a miss counts as budget + 1; target cem/uniform <= 0.20)")
    print("\n".join(summary))


if __name__ == "__main__":
    main()
