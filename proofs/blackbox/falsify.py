"""Falsification of a black box in the closed loop: the world families and properties of
``proofs.fuzz`` (collisions, deadlocks in reachable worlds), episodes in the reference simulator.

Hypothesis draws worlds from ``proofs.fuzz.worlds`` and drives the black box through each with
``proofs.blackbox.adapter``; a failing world is shrunk, then run again, and reported ``refuted``
only when the rerun is the same episode bit for bit (or raises the same way). An exception or a
malformed command of the function inside an episode is a finding with the input that caused it.
The reference simulator runs Python per step (the compiled loop cannot call a user's function),
so a black-box campaign affords far fewer episodes than a built-in controller's: ``not_refuted``
says how many ran.
"""

from __future__ import annotations

import json
import time
from dataclasses import dataclass, field

from hypothesis import Phase, given, reject

from nav_impl.sim.episode import Episode
from nav_impl.sim.reachability import reachable
from nav_impl.sim.sonar import sonar_model
from proofs.blackbox.adapter import run_black_box
from proofs.blackbox.evidence import BlackBoxResult
from proofs.blackbox.function import BlackBox, ControllerFault
from proofs.fuzz.campaign import FUZZ_LIMITS, PROPERTIES, Property
from proofs.fuzz.seeding import Refuted, campaign_seed, run_search, seeded_search
from proofs.fuzz.worlds import FAMILIES, FuzzCase, fuzz_cases
from proofs.records import BlackBoxWitness
from proofs.results import Verdict
from spec.derived import zone_m

#: Closed-loop properties a black-box campaign tries to refute (``proofs.fuzz.campaign``'s).
SIM_PROPERTIES = tuple(PROPERTIES)


@dataclass(frozen=True)
class Ran:
    """One episode of a drawn case: the episode, or the fault that ended it; feasibility if asked."""

    episode: Episode | None
    fault: ControllerFault | None
    feasible: bool | None


def run_case(box: BlackBox, case: FuzzCase, prop: Property, sensor: str, seed: int) -> Ran:
    """The black box in ``case``'s world (a fault of the function ends the episode)."""
    feasible = reachable(case.world, case.start[:2], case.goal, zone_m(box.params)) if prop.needs_feasibility else None
    try:
        ep = run_black_box(box, case.world, case.start, case.goal, sonar_model(sensor), seed=seed, limits=FUZZ_LIMITS)
    except ControllerFault as fault:
        return Ran(None, fault, feasible)
    return Ran(ep, None, feasible)


def _fails(prop: Property, ran: Ran) -> bool:
    return ran.fault is not None or (ran.episode is not None and prop.fails(ran.episode, ran.feasible))


@dataclass
class _Search:
    examples: int = 0
    out_of_time: bool = False
    failing: list[tuple[FuzzCase, Ran]] = field(default_factory=list)
    failing_keys: set[str] = field(default_factory=set)


def falsify_property(
    box: BlackBox, prop_id: str, *, examples: int = 20, seed: int = 0, sensor: str = "ray", budget_s: float = 300.0
) -> BlackBoxResult:
    """Search ``FAMILIES`` worlds for an episode that refutes the closed-loop property ``prop_id``."""
    prop = PROPERTIES[prop_id]
    t0 = time.monotonic()
    t_end = time.process_time() + budget_s  # CPU time: a loaded machine does not cut the search short
    found = _Search()

    @seeded_search(examples, campaign_seed(seed, prop.id, box.name, sensor), [Phase.generate, Phase.shrink])
    @given(case=fuzz_cases(box.params, FAMILIES))
    def search(case: FuzzCase) -> None:
        key = repr((case.world.obstacles, case.start, case.goal))
        if time.process_time() > t_end:
            if not found.failing:
                found.out_of_time = True
                reject()
            if key in found.failing_keys:  # out of time while shrinking: answer from memory
                raise Refuted
            return
        ran = run_case(box, case, prop, sensor, seed)
        if not found.failing:
            found.examples += 1
        if _fails(prop, ran):
            found.failing.append((case, ran))
            found.failing_keys.add(key)
            raise Refuted

    run_search(search)
    seconds = time.monotonic() - t0
    note = " (CPU budget reached)" if found.out_of_time else ""
    if not found.failing:
        per = seconds / max(found.examples, 1)
        return BlackBoxResult(
            prop.id,
            prop.statement,
            Verdict.not_refuted,
            "simulation",
            found.examples,
            f"no counterexample in {found.examples} episodes{note} of the reference simulator ({per:.2f} s an episode: "
            "the compiled loop cannot run a Python function); a search, not a proof",
            seconds,
        )
    case, ran = found.failing[-1]  # hypothesis runs its shrunk example last
    return _refuted(box, prop, case, ran, sensor, seed, found.examples, seconds)


def _refuted(
    box: BlackBox, prop: Property, case: FuzzCase, ran: Ran, sensor: str, seed: int, examples: int, seconds: float
) -> BlackBoxResult:
    again = run_case(box, case, prop, sensor, seed)
    world = {
        "family": case.family,
        "start": list(case.start),
        "goal": list(case.goal),
        "obstacles": [repr(o) for o in case.world.obstacles],
        "sensor": sensor,
        "seed": seed,
    }
    if ran.fault is not None:
        fault = ran.fault
        replayed = again.fault is not None and again.fault.problem == fault.problem
        c = fault.call
        witness = BlackBoxWitness(
            f"the function {fault.problem} inside an episode",
            c.readings,
            c.goal,
            c.pose,
            episode=json.dumps(world),
            replayed=replayed,
        )
        message = f"the function failed inside an episode of a shrunk {case.family} world after {examples} episodes"
    else:
        ep = ran.episode
        assert ep is not None
        replayed = again.episode is not None and again.episode.digest() == ep.digest()
        world |= {"outcome": ep.outcome, "time_s": round(ep.time_s, 4), "reason": ep.reason, "digest": ep.digest()}
        witness = BlackBoxWitness(f"{ep.outcome}: {ep.reason}", episode=json.dumps(world), replayed=replayed)
        obstacles = len(case.world.obstacles)
        message = f"{ep.outcome} after {ep.time_s:.1f} s in a shrunk {case.family} world of {obstacles} obstacle(s)"
        message += f", found within {examples} episodes"
    if not replayed:
        return BlackBoxResult(
            prop.id,
            prop.statement,
            Verdict.error,
            "simulation",
            examples,
            f"{message}: does not replay (is the function deterministic?)",
            seconds,
        )
    return BlackBoxResult(
        prop.id, prop.statement, Verdict.refuted, "simulation", examples, f"{message}; replays bit for bit", seconds, witness
    )


__all__ = ["SIM_PROPERTIES", "Ran", "falsify_property", "run_case"]
