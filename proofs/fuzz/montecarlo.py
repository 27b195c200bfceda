"""Monte-Carlo campaigns: many independent closed-loop episodes in random worlds, on many cores.

Where a hypothesis campaign searches (and so its examples are neither independent nor equally
likely), a Monte-Carlo campaign samples: episode ``i`` runs in the world that the families'
strategies (``proofs.fuzz.worlds``, the same ones the searches use) draw from a random stream
seeded by (seed, i) alone. So the episodes are independent and identically distributed, their
outcome rates have honest confidence intervals (``proofs.fuzz.rates``), any worker can run any
index, and a failure is redrawn from its index. Episodes run in chunks on an executor
(``proofs.fuzz.backends``: local processes, ray or dask). Collisions and deadlocks are saved as
scenario files that ``navproof replay`` reproduces.

Drawing one world outside a hypothesis test uses hypothesis internals (``ConjectureData`` and
``BuildContext``); ``tests/proofs/fuzz/test_montecarlo.py`` fails if they stop drawing the same
world for the same index.
"""

from __future__ import annotations

import random
import time
from collections import Counter
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from functools import partial
from pathlib import Path

from hypothesis.control import BuildContext
from hypothesis.errors import StopTest
from hypothesis.internal.conjecture.data import ConjectureData

from nav_impl.controller import Controller
from nav_impl.fast import run_episode
from nav_impl.sim.episode import OUTCOMES
from nav_impl.sim.sonar import sonar_model
from proofs import __version__
from proofs.fuzz.backends import Backend, local_backend
from proofs.fuzz.campaign import FUZZ_LIMITS, EpisodeRunner, ending, scenario_for
from proofs.fuzz.rates import rate
from proofs.fuzz.robustness import collision_robustness
from proofs.fuzz.seeding import campaign_seed, pinned_constants
from proofs.fuzz.worlds import FAMILIES, FuzzCase, fuzz_cases
from proofs.obligation import Obligation, Outcome
from proofs.records import CampaignDetails, EpisodeLimits, EpisodeRecord, FuzzWitness, SonarSetup, Tally
from proofs.render.atomic import write_text_atomic
from proofs.results import Verdict
from spec.configs import Config, Selected

#: Episodes listed as the worst by least clearance.
WORST = 5
#: Failures saved as scenario files at most (the rest are counted).
MAX_SAVED = 50

STATEMENT = "Over independent random worlds of the generated families, the robot's footprint never touches an obstacle."


@dataclass(frozen=True)
class Plan:
    """What every episode of one campaign shares: configuration, sonar model, families, seed, runner."""

    config: Config
    sensor: str
    families: tuple[str, ...]
    seed: int
    runner: EpisodeRunner = run_episode


@dataclass(frozen=True)
class Ran:
    """One episode's end, as a worker sends it back (the scenario text only for a failure)."""

    record: EpisodeRecord
    state: str
    obstacle: str
    sector: str
    reason: str
    pose: tuple[float, float, float]
    obstacles: int
    scenario_text: str = ""


def draw_case(plan: Plan, index: int) -> FuzzCase:
    """The world of episode ``index``: the families' strategies driven by a stream seeded by
    (seed, index) only, so every process draws the same world for the same index."""
    strategy = fuzz_cases(plan.config.params, plan.families)
    with pinned_constants():
        for attempt in range(100):
            rng = random.Random(campaign_seed(plan.seed, "montecarlo", plan.config.name, str(index), str(attempt)))
            data = ConjectureData(random=rng)
            try:
                with BuildContext(data, is_final=False, wrapped_test=draw_case):
                    case: FuzzCase = data.draw(strategy)
                return case
            except StopTest:  # the stream ran past hypothesis's size limit: draw again
                continue
    raise AssertionError(f"no world drawn for index={index!r}")


def run_chunk(plan: Plan, indices: Sequence[int]) -> list[Ran]:
    """Run the episodes ``indices`` of ``plan`` (what a worker does)."""
    cfg = plan.config
    controller = Controller(cfg.variant, cfg.params, law=cfg.law, policy_name=cfg.policy)
    out = []
    for i in indices:
        case = draw_case(plan, i)
        sc = scenario_for(case, cfg, plan.sensor, plan.seed, name=f"montecarlo-{cfg.name}-{plan.sensor}-seed{plan.seed}-{i}")
        ep = plan.runner(controller, sc.world, sc.start, sc.goal, sc.sonar, seed=sc.seed, limits=sc.limits)
        failed = ep.outcome in ("collision", "deadlock")
        text = sc.with_expected(ep).dumps(__version__) if failed else ""
        obstacle, sector, pose = ending(sc, ep)
        record = EpisodeRecord(i, case.family, ep.outcome, ep.time_s, ep.min_clearance_m, collision_robustness(ep))
        state = ep.states[-1] if ep.states else ""
        out.append(Ran(record, state, obstacle, sector, ep.reason, pose, len(sc.world.obstacles), text))
    return out


def _chunks(episodes: int, workers: int) -> list[range]:
    # Small enough to keep every worker busy to the end and the progress bar moving, large enough
    # that sending a chunk costs little beside its episodes.
    size = max(1, min(25, episodes // (4 * workers) or 1))
    return [range(a, min(a + size, episodes)) for a in range(0, episodes, size)]


def run_montecarlo(
    config: Config,
    sensor: str,
    *,
    episodes: int,
    seed: int,
    families: tuple[str, ...] = FAMILIES,
    workers: int = 1,
    backend: Backend | None = None,
    save_dir: str | None = None,
    progress: Callable[[int, int], None] | None = None,
    runner: EpisodeRunner = run_episode,
) -> Outcome:
    """Run ``episodes`` episodes (see the module docstring): refuted when any collides, with the
    collision of least robustness as witness; the details hold every rate with its interval."""
    assert episodes >= 1 and workers >= 1, (episodes, workers)
    plan = Plan(config, sensor, families, seed, runner)
    backend = backend or local_backend(workers)
    t0 = time.monotonic()
    ran: list[Ran] = []
    for chunk in backend.map_unordered(run_chunk, plan, _chunks(episodes, workers)):
        ran.extend(chunk)
        if progress is not None:
            progress(len(ran), episodes)
    seconds = time.monotonic() - t0
    ran.sort(key=lambda r: r.record.index)
    counts = Counter(r.record.outcome for r in ran)
    failures = [r for r in ran if r.record.outcome in ("collision", "deadlock")]
    saved = []
    for r in failures[:MAX_SAVED]:
        path = ""
        if save_dir is not None:
            path = str(Path(save_dir) / f"montecarlo-{config.name}-{sensor}-seed{seed}-{r.record.index}.json")
            write_text_atomic(path, r.scenario_text)
        saved.append(replace(r.record, scenario_file=path))
    sonar = sonar_model(sensor)
    details = CampaignDetails(
        sensor=sensor,
        sonar=SonarSetup(sonar.name, **{k: v for k, v in sonar.to_dict().items() if k != "model"}),
        seed=seed,
        episodes=len(ran),
        families=tuple(Tally(f, n) for f, n in sorted(Counter(r.record.family for r in ran).items())),
        backend=backend.name,
        workers=workers,
        episodes_per_s=len(ran) / seconds if seconds > 0 else 0.0,
        rates=tuple(rate(o, counts.get(o, 0), len(ran)) for o in OUTCOMES),
        worst=tuple(r.record for r in sorted(ran, key=lambda r: (r.record.min_clearance_m, r.record.index))[:WORST]),
        failures=tuple(saved),
        failures_total=len(failures),
        limits=EpisodeLimits(**FUZZ_LIMITS.to_dict()),
    )
    collision = details.rate("collision")
    assert collision is not None
    rates = ", ".join(r.line() for r in details.rates if r.count)
    if not collision.count:
        return Outcome(
            Verdict.not_refuted,
            message=f"no collision in {len(ran)} episodes ({rates}); collision rate below {collision.high:.2%} at 95 %",
            details=details,
        )
    worst = min((r for r in ran if r.record.outcome == "collision"), key=lambda r: (r.record.robustness_m, r.record.index))
    scenario = next((s.scenario_file for s in saved if s.index == worst.record.index), "")
    witness = FuzzWitness(
        scenario=Path(scenario).name if scenario else f"episode {worst.record.index}",
        family=worst.record.family,
        outcome=worst.record.outcome,
        time_s=round(worst.record.time_s, 4),
        pose=tuple(round(x, 4) for x in worst.pose),
        state=worst.state,
        obstacles=worst.obstacles,
        min_clearance_m=round(worst.record.min_clearance_m, 6),
        obstacle=worst.obstacle,
        sector=worst.sector,
    )
    message = f"{collision.line()} in {len(ran)} episodes; {rates}"
    return Outcome(Verdict.refuted, witness=witness, message=message, details=details)


def _check(
    sel: Selected,
    sensor: str,
    episodes: int,
    seed: int,
    save_dir: str | None,
    progress: Callable[[int, int], None] | None,
    budget_s: float,
) -> Outcome:
    return run_montecarlo(sel.config, sensor, episodes=episodes, seed=seed, save_dir=save_dir, progress=progress)


def obligations(
    selected: Sequence[Selected],
    *,
    episodes: int,
    seed: int,
    sensors: Sequence[str],
    save_dir: str | None,
    progress: Callable[[int, int], None] | None = None,
) -> list[Obligation]:
    """One ``SIM-MC-NO-COLLISION-<SENSOR>`` campaign (kind ``campaign``) per configuration and sonar model."""
    return [
        Obligation(
            id=f"SIM-MC-NO-COLLISION-{sensor.upper()}",
            kind="campaign",
            statement=f"{STATEMENT} (sonar model {sensor}, {episodes} episodes)",
            role=sel.role,
            variant=sel.config.name,
            check=partial(_check, sel, sensor, episodes, seed, save_dir, progress),
            stage="campaign",
        )
        for sel in selected
        for sensor in sensors
    ]


__all__ = ["MAX_SAVED", "obligations", "STATEMENT", "WORST", "Plan", "Ran", "draw_case", "run_chunk", "run_montecarlo"]
