"""Falsification campaigns: hypothesis searches generated worlds for a collision or a deadlock.

A campaign checks one property for one configuration and one sonar model. Each example is a
whole closed-loop episode through the compiled controller; ``hypothesis.target`` drives the
episode's robustness down (``proofs.fuzz.robustness``: ``contact_robustness``, the minimum
clearance with the time to contact and the blind-gap exposure, for collisions;
``deadlock_robustness``, the margin to the deadlock rules and the goal progress, for deadlocks).
At a seed whose hypothesis search finds nothing, a guided arm (``_guided``) minimises the same
robustness with CMA-ES over the property's planted boxes of world parameters
(``proofs.fuzz.planted``: one pole or wall anywhere near the route, a U, a passage), as
falsifiers such as S-TaLiRo and VerifAI do. Each seed draws the same examples and points in any
process (``proofs.fuzz.seeding``); over several seeds, the details say at how many it was refuted.
A failure is shrunk by hypothesis (the guided arm's is reported whole), saved as a scenario file
and replayed from that file's text, bit for bit, before it is reported ``refuted``. A campaign
that finds nothing reports ``not_refuted`` with the number of examples it tried: never ``proved``.
"""

from __future__ import annotations

import math
import time
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from functools import partial
from pathlib import Path

import numpy as np
from hypothesis import Phase, given, reject, target

from nav_impl.controller import Controller
from nav_impl.fast import run_episode
from nav_impl.geometry import Array
from nav_impl.sim.collision import Footprint, clearance
from nav_impl.sim.contact import contact_sector
from nav_impl.sim.deadlock import Limits
from nav_impl.sim.episode import Episode
from nav_impl.sim.kinematics import wrap
from nav_impl.sim.reachability import reachable
from nav_impl.sim.scenario import Scenario, loads_scenario
from nav_impl.sim.sonar import sonar_model
from proofs import __version__
from proofs.fuzz.optimise import cma_es
from proofs.fuzz.planted import INVALID, PLANTED, Planted
from proofs.fuzz.robustness import contact_robustness, deadlock_robustness
from proofs.fuzz.seeding import Refuted, campaign_seed, run_search, seeded_search
from proofs.fuzz.worlds import FAMILIES, START_MARGIN_M, FuzzCase, fuzz_cases
from proofs.obligation import Outcome
from proofs.records import EpisodeLimits, FuzzDetails, FuzzWitness, SeedRun, SeedStability, SonarSetup, Tally
from proofs.render.atomic import write_text_atomic
from proofs.results import Verdict
from spec.configs import Config
from spec.derived import zone_m
from spec.params import Params

#: Episode limits of fuzzed tasks (goals lie 1.5-5.5 m away).
FUZZ_LIMITS = Limits(time_limit_s=90.0, stall_s=3.0, progress_window_s=20.0, progress_m=0.05)

#: Population of the guided arm's CMA-ES (measured best of 6-10 on the planted pole: benchmarks/bench_robustness.py).
GUIDED_POPULATION = 6

Progress = Callable[[int, int], None]

#: Runs one episode: ``nav_impl.sim.episode.run_episode``'s signature (the compiled loop has it too).
EpisodeRunner = Callable[..., Episode]


@dataclass(frozen=True)
class Property:
    """A closed-loop property a campaign tries to refute: what refutes it, and its robustness
    (``proofs.fuzz.robustness``: larger is farther from failing), which ``hypothesis.target``
    drives down."""

    id: str
    statement: str
    needs_feasibility: bool
    fails: Callable[[Episode, bool | None], bool]
    robustness: Callable[[Episode, bool | None, FuzzCase, Params], float]
    #: Planted boxes (``proofs.fuzz.planted``, by name) the guided arm searches at a seed whose
    #: hypothesis search found nothing.
    boxes: tuple[str, ...] = ()


def _collides(episode: Episode, feasible: bool | None) -> bool:
    return episode.outcome == "collision"


def _clearance_robustness(episode: Episode, feasible: bool | None, case: FuzzCase, params: Params) -> float:
    return contact_robustness(episode, params.range_max_m)


def _deadlocks(episode: Episode, feasible: bool | None) -> bool:
    return episode.outcome == "deadlock" and bool(feasible)


def _progress_robustness(episode: Episode, feasible: bool | None, case: FuzzCase, params: Params) -> float:
    # An infeasible world cannot refute the property: nothing to climb toward there.
    return deadlock_robustness(episode, case.goal, FUZZ_LIMITS, params.period_s) if feasible else 2.0


PROPERTIES = {
    "SIM-NO-COLLISION": Property(
        "SIM-NO-COLLISION",
        "From a collision-free start, the robot's footprint never touches an obstacle in any generated world.",
        False,
        _collides,
        _clearance_robustness,
        ("pole between beams", "wall end at a front corner"),
    ),
    "SIM-NO-DEADLOCK": Property(
        "SIM-NO-DEADLOCK",
        "In every generated world where a disk of radius R + D_s can travel from start to goal, "
        "the robot never deadlocks (stalls or stops making progress; thresholds in details).",
        True,
        _deadlocks,
        _progress_robustness,
        ("U-trap", "Pause trap"),
    ),
}


def ending(sc: Scenario, ep: Episode) -> tuple[str, str, tuple[float, float, float]]:
    """How an episode of ``sc`` ended, for its finding class: the obstacle hit (``index:type``) and
    the sonar sector of its touching point for a collision ("" otherwise), and the pose at contact
    (heading wrapped) or at the end."""
    if ep.contact is None:
        return "", "", ep.final_pose
    ob = sc.world.obstacles[ep.contact.obstacle]
    x, y, th = ep.contact.pose
    sector = contact_sector(ob, Footprint.of(sc.params), ep, sc.params, sc.sonar.aperture_rad)
    return f"{ep.contact.obstacle}:{type(ob).__name__.lower()}", sector, (x, y, wrap(th))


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


@dataclass
class _Search:
    """What one seed's search saw (mutable while hypothesis runs it)."""

    seed: int
    examples: int = 0
    guided: int = 0  # of the examples, the guided arm's episodes
    shrink_episodes: int = 0
    infeasible: int = 0
    min_clearance_m: float = math.inf
    out_of_time: bool = False
    outcomes: Counter[str] = field(default_factory=Counter)
    families: Counter[str] = field(default_factory=Counter)
    failing: list[tuple[FuzzCase, Scenario, Episode, bool | None]] = field(default_factory=list)
    failing_keys: set[str] = field(default_factory=set)


def _search(
    prop: Property,
    config: Config,
    sensor: str,
    seed: int,
    *,
    examples: int,
    t_end: float,
    families: tuple[str, ...],
    targeting: bool,
    shrink: bool,
    runner: EpisodeRunner,
    on_example: Callable[[], None],
    guided: int = 0,
) -> _Search:
    """One hypothesis search at one seed: stops at the first failure (shrunk when ``shrink``); when
    it finds none, the guided arm (``_guided``) searches up to ``guided`` more points."""
    found = _Search(seed)
    controller = Controller(config.variant, config.params, law=config.law, policy_name=config.policy)
    phases = [Phase.generate, *([Phase.target] if targeting else []), *([Phase.shrink] if shrink else [])]

    def fails(case: FuzzCase) -> bool:
        if time.process_time() > t_end:
            if not found.failing:
                found.out_of_time = True  # the search itself was cut, not only its shrinking
                reject()
            # Out of time while shrinking: answer from memory so that shrinking stops at once
            # and hypothesis's final replay of its best example still fails.
            return _key(case) in found.failing_keys
        sc = scenario_for(case, config, sensor, seed)
        ep = runner(controller, sc.world, sc.start, sc.goal, sc.sonar, seed=sc.seed, limits=sc.limits)
        feasible = _feasible(case, config) if prop.needs_feasibility else None
        if found.failing:
            found.shrink_episodes += 1
        else:
            found.examples += 1
            found.outcomes[ep.outcome] += 1
            found.families[case.family] += 1
            found.min_clearance_m = min(found.min_clearance_m, ep.min_clearance_m)
            found.infeasible += feasible is False
            on_example()
        # One label, not one per family: the optimiser then spends its whole budget climbing from the
        # closest call so far (benchmarks/bench_search.py measured per-family labels as no help).
        target(-prop.robustness(ep, feasible, case, config.params), label=prop.id)
        if not prop.fails(ep, feasible):
            return False
        found.failing.append((case, sc, ep, feasible))
        found.failing_keys.add(_key(case))
        return True

    @seeded_search(examples, campaign_seed(seed, prop.id, config.name, sensor), phases)
    @given(case=fuzz_cases(config.params, families))
    def search(case: FuzzCase) -> None:
        # One raise for every failure, remembered or run: hypothesis tells failures apart by where
        # they were raised, and two places made it report a remembered one as a flaky failure.
        if fails(case):
            raise Refuted

    run_search(search)
    if guided and prop.boxes and not found.failing and not found.out_of_time:
        _guided(prop, config, sensor, found, points=guided, t_end=t_end, runner=runner, on_example=on_example)
    return found


#: The world families of the guided arm's boxes.
_BOX_FAMILIES = frozenset(p.family for p in PLANTED)


class _OutOfTime(Exception):
    """Raised inside the guided arm's robustness when the seed's time is up."""


def _guided(
    prop: Property,
    config: Config,
    sensor: str,
    found: _Search,
    *,
    points: int,
    t_end: float,
    runner: EpisodeRunner,
    on_example: Callable[[], None],
) -> None:
    """The guided arm: restarted CMA-ES (``proofs.fuzz.optimise.cma_es``) over each of the
    property's planted boxes in turn (an even share of ``points`` each), minimising the property's
    own robustness, from a generator seeded by the seed and the campaign's names alone. Stops at
    the first episode that fails the property, which joins ``found`` as its counterexample (whole,
    not shrunk: a box's world has one obstacle or one U or passage)."""
    controller = Controller(config.variant, config.params, law=config.law, policy_name=config.policy)
    footprint = Footprint.of(config.params)
    boxes = [p for p in PLANTED if p.name in prop.boxes]

    def robustness(planted: Planted, x: Array) -> float:
        if time.process_time() > t_end:
            raise _OutOfTime
        task = planted.task(x)
        if clearance(task.world, footprint, task.start)[0] <= START_MARGIN_M:
            return INVALID
        if float(task.world.distance_to_points(*task.goal)) <= footprint.reach_m + 0.05:
            return INVALID
        case = FuzzCase(planted.family, task.world, task.start, task.goal)
        sc = scenario_for(case, config, sensor, found.seed)
        ep = runner(controller, sc.world, sc.start, sc.goal, sc.sonar, seed=sc.seed, limits=sc.limits)
        feasible = _feasible(case, config) if prop.needs_feasibility else None
        found.examples += 1
        found.guided += 1
        found.outcomes[ep.outcome] += 1
        found.families[case.family] += 1
        found.min_clearance_m = min(found.min_clearance_m, ep.min_clearance_m)
        found.infeasible += feasible is False
        on_example()
        if prop.fails(ep, feasible):
            found.failing.append((case, sc, ep, feasible))
            return 0.0
        # Only a failure of the property may stop the optimiser: a robustness at most 0 elsewhere
        # (possible for deadlocks in an infeasible world) is lifted just above 0.
        return max(prop.robustness(ep, feasible, case, config.params), 1e-9)

    for k, planted in enumerate(boxes):
        rng = np.random.default_rng(campaign_seed(found.seed, "guided", prop.id, config.name, sensor, planted.name))
        share = points // len(boxes) + (k < points % len(boxes))
        try:
            cma_es(partial(robustness, planted), planted.box, rng, share, population=GUIDED_POPULATION)
        except _OutOfTime:
            found.out_of_time = True
            return
        if found.failing:
            return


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
    seeds: int = 1,
    runner: EpisodeRunner = run_episode,
    guided: int = 0,
) -> Outcome:
    """Search for a counterexample to one property (by id, or given) over worlds of ``families``,
    at seeds ``seed`` .. ``seed + seeds - 1`` with ``examples`` each; see the module docstring.
    Refuted when any seed refutes (the counterexample of the first such seed, from ``seed`` on, is
    shrunk and reported); with more than one seed the details say at how many seeds it was refuted.
    ``targeting=False`` drops hypothesis's target phase (to measure what targeting buys);
    ``runner`` runs each episode (the reference simulator unless another loop is injected);
    ``guided`` is the guided arm's budget of points a seed (``_guided``; 0: none)."""
    prop = PROPERTIES[prop] if isinstance(prop, str) else prop
    assert seeds >= 1, seeds
    # The budget is this process's CPU time: a loaded machine, which shares the CPU, does not cut a
    # campaign short (as z3's budgets are in resource units: proofs.smt.budget).
    t0 = time.process_time()
    t_stop = t0 + max(1.0, 0.85 * budget_s - 1.0)
    done = 0

    def tick() -> None:
        nonlocal done
        done += 1
        if progress:
            progress(done, (examples + guided) * seeds)

    runs: list[_Search] = []
    for k in range(seeds):
        s = seed + k
        # Each seed gets an even share of what is left, so a slow seed cannot starve the rest.
        t_end = time.process_time() + (t_stop - time.process_time()) / (seeds - k)
        # Only the first seed shrinks as it goes; a later seed's failure is shrunk by a rerun.
        runs.append(
            _search(
                prop,
                config,
                sensor,
                s,
                examples=examples,
                t_end=t_end,
                families=families,
                targeting=targeting,
                shrink=k == 0,
                runner=runner,
                on_example=tick,
                guided=guided,
            )
        )
    # A shrunk counterexample of hypothesis reads best: the guided arm's is reported only when no
    # seed's hypothesis search found one.
    reported = next((r for r in runs if r.failing and not r.guided), next((r for r in runs if r.failing), runs[0]))
    if reported.failing and not reported.guided and reported is not runs[0]:
        # The same seed draws the same examples again (proofs.fuzz.seeding), now shrinking; should
        # the rerun run out of time before its failure, the unshrunk failure is reported.
        rerun = _search(
            prop,
            config,
            sensor,
            reported.seed,
            examples=examples,
            t_end=max(t_stop, time.process_time() + 1.0),
            families=families,
            targeting=targeting,
            shrink=True,
            runner=runner,
            on_example=lambda: None,
        )
        reported = rerun if rerun.failing else reported
    stability = None
    if seeds > 1:
        stability = SeedStability.of(
            examples + guided,
            tuple(
                SeedRun(r.seed, Verdict.refuted if r.failing else Verdict.not_refuted, r.examples, r.out_of_time) for r in runs
            ),
        )
    sonar = sonar_model(sensor)
    details = FuzzDetails(
        property=prop.id,
        sensor=sensor,
        sonar=SonarSetup(sonar.name, **{k: v for k, v in sonar.to_dict().items() if k != "model"}),
        seed=reported.seed,
        examples=reported.examples,
        shrink_episodes=reported.shrink_episodes,
        outcomes=tuple(Tally(k, n) for k, n in reported.outcomes.items()),
        families=tuple(Tally(k, n) for k, n in reported.families.items()),
        min_clearance_m=float(min(r.min_clearance_m for r in runs)),
        limits=EpisodeLimits(**FUZZ_LIMITS.to_dict()),
        infeasible_worlds=reported.infeasible if prop.needs_feasibility else None,
        stability=stability,
    )
    budget_note = " (CPU budget reached)" if any(r.out_of_time for r in runs) else ""
    over = f"; {stability.line()}" if stability is not None else ""
    if not reported.failing:
        total = sum(r.examples for r in runs)
        by_arm = sum(r.guided for r in runs)
        arm = f" ({by_arm} of them by the guided arm)" if by_arm else ""
        return Outcome(
            Verdict.not_refuted,
            message=f"no counterexample in {total} examples{arm}{budget_note}{over}; a search, not a proof",
            details=details,
        )
    return _report(prop, config, sensor, reported.seed, reported.failing[-1], save_dir, details, budget_note + over)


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
    obstacle, sector, end = ending(sc, ep)
    reason = "" if ep.contact is not None else ep.reason
    pose = tuple(round(x, 4) for x in end)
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
    how = "found by the guided arm (CMA-ES over its box, not shrunk)" if case.family in _BOX_FAMILIES else "shrunk"
    msg = (
        f"{ep.outcome} after {ep.time_s:.1f} s in a {case.family} world of {len(sc.world.obstacles)} obstacle(s), "
        f"{how}, within {details.examples} examples{budget_note}; {where}; replays bit for bit"
    )
    return Outcome(Verdict.refuted, witness=witness, message=msg, details=details)
