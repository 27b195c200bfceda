"""Property-based tests of a black box against the command-level catalogue (``spec.commands``).

For each property, hypothesis draws readings, a goal and a pose from the property's domain
(``sonar``: readings in [0, range_max] with every rule threshold and its neighbouring doubles,
finite goal and pose; ``double``: any double, NaN and infinities included, mixed with those) and
calls the function. An input that meets a question's premise and gets the forbidden command, or
on which the function raises or returns no pair of numbers, is shrunk, replayed on the function
and reported ``refuted``; no such input is ``not_refuted`` with the example count, never ``proved``.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import dataclass, field

from hypothesis import Phase, given
from hypothesis import strategies as st

from proofs.blackbox.evidence import BlackBoxResult
from proofs.blackbox.function import BlackBox, Call, ControllerFault, as_call
from proofs.blackbox.judge import judge
from proofs.fuzz.seeding import Refuted, campaign_seed, run_search, seeded_search
from proofs.fuzz.strategies import poses, reading_for_distance, sonar_vectors
from proofs.records import BlackBoxWitness
from proofs.results import Verdict
from spec.commands import CommandProperty, Forbid
from spec.derived import param_values, zone_m
from spec.params import Params
from spec.regions import regions


def _any_double() -> st.SearchStrategy[float]:
    return st.one_of(st.sampled_from((math.nan, math.inf, -math.inf, 0.0, -0.0)), st.floats())


def one_near(params: Params, sensors: Sequence[int], low_m: float, high_m: float) -> st.SearchStrategy[list[float]]:
    """Readings with one of ``sensors`` echoing in [low_m, high_m) and every other echo beyond oP1:
    the premises of CMD-NO-FORWARD-IN-ZONE (one echo in the zone) and CMD-TURN-TOWARD-OPEN (one side
    sensor between the zone and oP1), which uniform readings seldom meet."""
    rm, n = params.range_max_m, len(params.sensors)
    op1 = param_values(params)["op1_m"]

    def reading(i: int, distance_m: float) -> float:
        return min(reading_for_distance(params, i, distance_m) or 0.0, rm)

    far = st.floats(max(reading(i, op1) for i in range(n)), rm, allow_nan=False)

    @st.composite
    def draw(draw_: st.DrawFn) -> list[float]:
        d = [draw_(far) for _ in range(n)]
        i = draw_(st.sampled_from(sorted(sensors)))
        d[i] = draw_(st.floats(reading(i, low_m), reading(i, high_m), allow_nan=False, exclude_max=True))
        return d

    return draw()


def free_space(params: Params) -> st.SearchStrategy[list[float]]:
    """Readings whose every echo is at or beyond R_th: the premise of CMD-GOAL-HEADING."""
    rm, n = params.range_max_m, len(params.sensors)
    start = max(min(reading_for_distance(params, i, params.threshold_m) or rm, rm) for i in range(n))
    return st.lists(st.floats(start, rm, allow_nan=False), min_size=n, max_size=n)


def calls(params: Params, domain: str) -> st.SearchStrategy[Call]:
    """Inputs of the function in ``domain`` (``nonfinite`` is treated as ``double``)."""
    reg = regions(params)
    sides = sorted({*reg.left, *reg.right} - set(reg.centre))
    finite = st.one_of(
        sonar_vectors(params),
        one_near(params, range(len(params.sensors)), 0.0, zone_m(params)),
        one_near(params, sides, zone_m(params), param_values(params)["op1_m"]),
        free_space(params),
    )
    coord = st.floats(-10.0, 10.0, allow_nan=False)
    # Goals near the robot too: the goal tolerance and the tightest arcs live there.
    near = st.tuples(st.floats(-1.0, 1.0, allow_nan=False), st.floats(-1.0, 1.0, allow_nan=False))
    sonar = _calls(finite, poses(), st.one_of(st.tuples(coord, coord), near))
    if domain == "sonar":
        return sonar
    # Half the draws stay in the sonar domain, so that the premises about finite inputs keep being met.
    n, wild = len(params.sensors), _any_double()
    readings = st.one_of(finite, sonar_vectors(params, allow_invalid=True), st.lists(wild, min_size=n, max_size=n))
    anything = _calls(readings, st.one_of(poses(), st.tuples(wild, wild, wild)), st.tuples(wild, wild))
    return st.one_of(sonar, anything)


def _calls(
    readings: st.SearchStrategy[list[float]],
    pose: st.SearchStrategy[tuple[float, float, float]],
    goal_offset: st.SearchStrategy[tuple[float, float]],
) -> st.SearchStrategy[Call]:
    @st.composite
    def draw(draw_: st.DrawFn) -> Call:
        p = draw_(pose)
        off = draw_(goal_offset)
        return as_call(draw_(readings), (p[0] + off[0], p[1] + off[1]), p)

    return draw()


@dataclass
class _Found:
    """What one search saw (mutable while hypothesis runs it)."""

    examples: int = 0
    premise: int = 0
    failing: list[tuple[Forbid | None, Call, tuple[float, float] | None, str]] = field(default_factory=list)


def _fails(box: BlackBox, prop: CommandProperty, call: Call) -> tuple[Forbid | None, tuple[float, float] | None, str] | None:
    """The question ``call`` refutes, the command and the problem; None when it refutes none."""
    try:
        cmd = box.command(call)
    except ControllerFault as fault:
        return None, None, fault.problem
    for forbid in prop.forbids:
        j = judge(box.params, forbid, call, cmd)
        if j.violated:
            return (
                forbid,
                cmd,
                f"{forbid.label}: premise {' and '.join(forbid.premise) or '(any input)'} holds, command {forbid.violation}",
            )
    return None


def _met(box: BlackBox, prop: CommandProperty, call: Call, cmd: tuple[float, float]) -> bool:
    return any(judge(box.params, f, call, cmd).premise for f in prop.forbids)


def check_property(box: BlackBox, prop: CommandProperty, *, examples: int = 500, seed: int = 0) -> BlackBoxResult:
    """Hypothesis over ``prop``'s domain against the black box: ``refuted`` with a replayed
    witness, or ``not_refuted`` with the example count."""
    t0 = time.monotonic()
    found = _Found()

    @seeded_search(examples, campaign_seed(seed, prop.id, box.name), [Phase.generate, Phase.shrink])
    @given(call=calls(box.params, prop.domain))
    def search(call: Call) -> None:
        bad = _fails(box, prop, call)
        if not found.failing:
            found.examples += 1
        if bad is not None:
            forbid, cmd, problem = bad
            found.failing.append((forbid, call, cmd, problem))
            raise Refuted
        if not found.failing:
            found.premise += _met(box, prop, call, box.command(call))

    run_search(search)
    seconds = time.monotonic() - t0
    if not found.failing:
        return BlackBoxResult(
            prop.id,
            prop.statement,
            Verdict.not_refuted,
            "hypothesis",
            found.examples,
            f"no counterexample in {found.examples} examples ({found.premise} met a premise); a test, not a proof",
            seconds,
        )
    _, call, _, _ = found.failing[-1]  # hypothesis runs its shrunk example last
    return refuted_result(box, prop, call, "hypothesis", found.examples, seconds)


def refuted_result(
    box: BlackBox, prop: CommandProperty, call: Call, method: str, examples: int, seconds: float
) -> BlackBoxResult:
    """The result of a counterexample ``call``, replayed on the function first (error if it does not replay)."""
    again = _fails(box, prop, call)
    if again is None:
        return BlackBoxResult(
            prop.id, prop.statement, Verdict.error, method, examples, f"counterexample {call.line()} does not replay", seconds
        )
    forbid, cmd, problem = again
    rho = xi = None
    if forbid is not None and cmd is not None:
        j = judge(box.params, forbid, call, cmd)
        rho, xi = j.rho_m, j.xi_rad
    witness = BlackBoxWitness(problem, call.readings, call.goal, call.pose, cmd or (), rho, xi, replayed=True)
    where = "the function raised or returned no pair" if forbid is None else f"question {forbid.label!r}"
    return BlackBoxResult(
        prop.id,
        prop.statement,
        Verdict.refuted,
        method,
        examples,
        f"{where}: refuted after {examples} examples; the witness replays on the function",
        seconds,
        witness,
    )


__all__ = ["calls", "refuted_result", "check_property"]
