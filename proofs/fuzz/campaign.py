"""Falsification campaigns: hypothesis searches generated worlds for a collision or a deadlock.

A campaign checks one property for one configuration and one sonar model. Each example is a
whole closed-loop episode through the compiled controller; ``hypothesis.target`` climbs toward
failures (toward zero clearance for collisions, toward long stagnation for deadlocks). A failure
is shrunk by hypothesis, saved as a scenario file and replayed from that file's text, bit for
bit, before it is reported ``refuted``. A campaign that finds nothing reports ``not_refuted``
with the number of examples it tried: never ``proved``.
"""

from __future__ import annotations

import math
import time
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from hypothesis import HealthCheck, Phase, Verbosity, given, reject, settings, target
from hypothesis import seed as hypothesis_seed

from nav_impl.sim.collision import Footprint
from nav_impl.sim.contact import contact_sector
from nav_impl.sim.deadlock import Limits
from nav_impl.sim.episode import Episode
from nav_impl.sim.kinematics import wrap
from nav_impl.sim.reachability import reachable
from nav_impl.sim.scenario import Scenario, loads_scenario
from nav_impl.sim.sonar import sonar_model
from proofs import __version__
from proofs.fuzz.worlds import FAMILIES, FuzzCase, fuzz_cases
from proofs.obligation import Outcome
from proofs.records import EpisodeLimits, FuzzDetails, FuzzWitness, SonarSetup, Tally
from proofs.render.atomic import write_text_atomic
from proofs.results import Verdict
from spec.configs import Config
from spec.derived import zone_m

#: Episode limits of fuzzed tasks (goals lie 1.5-5.5 m away).
FUZZ_LIMITS = Limits(time_limit_s=90.0, stall_s=3.0, progress_window_s=20.0, progress_m=0.05)

Progress = Callable[[int, int], None]


@dataclass(frozen=True)
class Property:
    """A closed-loop property a campaign tries to refute: what refutes it, and what
    ``hypothesis.target`` maximises to get there (larger is nearer to a failure)."""

    id: str
    statement: str
    needs_feasibility: bool
    fails: Callable[[Episode, bool | None], bool]
    score: Callable[[Episode, bool | None], float]


def _collides(episode: Episode, feasible: bool | None) -> bool:
    return episode.outcome == "collision"


def _closeness(episode: Episode, feasible: bool | None) -> float:
    return -min(episode.min_clearance_m, 100.0)  # an empty world has infinite clearance


def _deadlocks(episode: Episode, feasible: bool | None) -> bool:
    return episode.outcome == "deadlock" and bool(feasible)


def _stagnation(episode: Episode, feasible: bool | None) -> float:
    return episode.stagnation_s if feasible else 0.0


PROPERTIES = {
    "SIM-NO-COLLISION": Property(
        "SIM-NO-COLLISION",
        "From a collision-free start, the robot's footprint never touches an obstacle in any generated world.",
        False,
        _collides,
        _closeness,
    ),
    "SIM-NO-DEADLOCK": Property(
        "SIM-NO-DEADLOCK",
        "In every generated world where a disk of radius R + D_s can travel from start to goal, "
        "the robot never deadlocks (stalls or stops making progress; thresholds in details).",
        True,
        _deadlocks,
        _stagnation,
    ),
}


class _Refuted(Exception):
    """Raised inside the hypothesis test to mark an example as a counterexample."""


def scenario_for(case: FuzzCase, config: Config, sensor: str, seed: int, name: str = "") -> Scenario:
    """The scenario that runs a drawn case under a configuration and sonar model."""
    return Scenario(
        world=case.world,
        start=case.start,
        goal=case.goal,
        variant=config.variant,
        law=config.law,
        policy=config.policy,
        params=config.params,
        sonar=sonar_model(sensor),
        seed=seed,
        limits=FUZZ_LIMITS,
        name=name,
        notes=f"family={case.family}",
    )


def _feasible(case: FuzzCase, config: Config) -> bool:
    return reachable(case.world, case.start[:2], case.goal, zone_m(config.params))


def _key(case: FuzzCase) -> str:
    return repr((case.world.obstacles, case.start, case.goal))


def run_campaign(
    prop: str | Property,
    config: Config,
    sensor: str,
    *,
    examples: int,
    seed: int,
    budget_s: float,
    save_dir: str | None,
    progress: Progress | None = None,
    families: tuple[str, ...] = FAMILIES,
    targeting: bool = True,
) -> Outcome:
    """Search for a counterexample to one property (by id, or given) over worlds of ``families``;
    see the module docstring. ``targeting=False`` drops hypothesis's target phase (to measure
    what targeting buys)."""
    prop = PROPERTIES[prop] if isinstance(prop, str) else prop
    prop_id = prop.id
    t_end = time.monotonic() + max(1.0, 0.85 * budget_s - 1.0)
    stats: dict[str, Any] = {"examples": 0, "shrink_episodes": 0, "infeasible": 0, "min_clearance_m": math.inf}
    outcomes: Counter[str] = Counter()
    family_counts: Counter[str] = Counter()
    failing: list[tuple[FuzzCase, Scenario, Episode, bool | None]] = []
    failing_keys: set[str] = set()
    out_of_time = False

    @settings(
        max_examples=examples,
        database=None,
        deadline=None,
        derandomize=False,
        print_blob=False,
        report_multiple_bugs=False,
        verbosity=Verbosity.quiet,
        suppress_health_check=list(HealthCheck),
        phases=(Phase.generate, Phase.target, Phase.shrink) if targeting else (Phase.generate, Phase.shrink),
    )
    @hypothesis_seed(seed)
    @given(case=fuzz_cases(config.params, families))
    def search(case: FuzzCase) -> None:
        nonlocal out_of_time
        if time.monotonic() > t_end:
            out_of_time = True
            if not failing:
                reject()
            # Out of time while shrinking: answer from memory so that shrinking stops at once
            # and hypothesis's final replay of its best example still fails.
            if _key(case) in failing_keys:
                raise _Refuted
            return
        sc = scenario_for(case, config, sensor, seed)
        ep = sc.run()
        feasible = _feasible(case, config) if prop.needs_feasibility else None
        if failing:
            stats["shrink_episodes"] += 1
        else:
            stats["examples"] += 1
            outcomes[ep.outcome] += 1
            family_counts[case.family] += 1
            stats["min_clearance_m"] = min(stats["min_clearance_m"], ep.min_clearance_m)
            stats["infeasible"] += feasible is False
            if progress:
                progress(stats["examples"], examples)
        # One label, not one per family: the optimiser then spends its whole budget climbing from the
        # closest call so far (benchmarks/bench_search.py measured per-family labels as no help).
        target(prop.score(ep, feasible), label=prop_id)
        if prop.fails(ep, feasible):
            failing.append((case, sc, ep, feasible))
            failing_keys.add(_key(case))
            raise _Refuted

    try:
        search()
    except _Refuted:
        pass
    sonar = sonar_model(sensor)
    details = FuzzDetails(
        property=prop_id,
        sensor=sensor,
        sonar=SonarSetup(sonar.name, **{k: v for k, v in sonar.to_dict().items() if k != "model"}),
        seed=seed,
        examples=stats["examples"],
        shrink_episodes=stats["shrink_episodes"],
        outcomes=tuple(Tally(k, n) for k, n in outcomes.items()),
        families=tuple(Tally(k, n) for k, n in family_counts.items()),
        min_clearance_m=float(stats["min_clearance_m"]),
        limits=EpisodeLimits(**FUZZ_LIMITS.to_dict()),
        infeasible_worlds=stats["infeasible"] if prop.needs_feasibility else None,
    )
    budget_note = " (time budget reached)" if out_of_time else ""
    if not failing:
        return Outcome(
            Verdict.not_refuted,
            message=f"no counterexample in {stats['examples']} examples{budget_note}; a search, not a proof",
            details=details,
        )
    return _report(prop, config, sensor, seed, failing[-1], save_dir, details, budget_note)


def _report(
    prop: Property,
    config: Config,
    sensor: str,
    seed: int,
    found: tuple[FuzzCase, Scenario, Episode, bool | None],
    save_dir: str | None,
    details: FuzzDetails,
    budget_note: str,
) -> Outcome:
    """Save the shrunk counterexample, replay it from its file text and build the outcome."""
    case, sc, ep, feasible = found
    name = f"{prop.id.lower()}-{config.name}-{sensor}-seed{seed}"
    scenario = Scenario(
        sc.world,
        sc.start,
        sc.goal,
        sc.variant,
        sc.law,
        sc.policy,
        sc.params,
        sc.sonar,
        sc.seed,
        sc.limits,
        name,
        f"{prop.id} counterexample found by navproof fuzz; family={case.family}",
        None,
    ).with_expected(ep)
    text = scenario.dumps(__version__)
    file_name = f"{name}.json"
    if save_dir is not None:
        write_text_atomic(Path(save_dir) / file_name, text)
        details = replace(details, scenario_file=str(Path(save_dir) / file_name))
    else:
        details = replace(details, scenario_json=text)
    replay = loads_scenario(text, file_name).run()
    details = replace(details, replayed=replay.digest() == ep.digest())
    if not details.replayed:
        return Outcome(
            Verdict.error,
            message=f"counterexample {file_name} does not replay bit for bit ({replay.outcome} vs {ep.outcome}): a toolkit bug",
            details=details,
        )
    obstacle, sector, reason = "", "", ep.reason
    pose = tuple(round(x, 4) for x in ep.final_pose)
    if ep.contact is not None:
        ob = sc.world.obstacles[ep.contact.obstacle]
        obstacle, reason = f"{ep.contact.obstacle}:{type(ob).__name__.lower()}", ""
        sector = contact_sector(ob, Footprint.of(sc.params), ep.contact.pose, sc.params, sc.sonar.aperture_rad)
        pose = (round(ep.contact.pose[0], 4), round(ep.contact.pose[1], 4), round(wrap(ep.contact.pose[2]), 4))
    witness = FuzzWitness(
        scenario=file_name,
        family=case.family,
        outcome=ep.outcome,
        time_s=round(ep.time_s, 4),
        pose=tuple(float(x) for x in pose),
        state=ep.states[-1] if ep.states else "",
        obstacles=len(sc.world.obstacles),
        min_clearance_m=round(ep.min_clearance_m, 6),
        obstacle=obstacle,
        sector=sector,
        reason=reason,
        feasible=feasible,
    )
    where = f"saved to {details.scenario_file}" if save_dir is not None else "not saved (no save dir)"
    msg = (
        f"{ep.outcome} after {ep.time_s:.1f} s in a shrunk {case.family} world of {len(sc.world.obstacles)} "
        f"obstacle(s), found within {details.examples} examples{budget_note}; {where}; replays bit for bit"
    )
    return Outcome(Verdict.refuted, witness=witness, message=msg, details=details)
