"""Closed-loop falsification of a user's run-time properties (spec.propfile ``never`` and ``command``).

z3 decides each such property over all inputs of one control step (``proofs.smt.userprops``);
here it is also monitored on every control period of simulated episodes, in the generated worlds
and sonar models of the collision and deadlock campaigns (``proofs.fuzz.campaign.run_campaign``:
hypothesis, targeting, shrinking, the scenario saved and replayed bit for bit). A tick violates
the property when its premise holds on that tick's readings and Eq. 8's (rho, xi) and the state
(``never``) or the command (``command``) is a forbidden one; both are evaluated by a monitor
pipeline compiled from the same rule-language source (the property's premise and requirement over
the controller's own commands), so the monitor computes what the controller computed. A campaign
that finds nothing is ``not_refuted`` with its episode count, never ``proved``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace
from functools import partial

import numpy as np

from nav_impl.compile import CompiledPipeline, compile_pipeline
from nav_impl.sim.episode import Episode, goal_polar_scalar
from proofs.fuzz.campaign import Property, run_campaign
from proofs.fuzz.worlds import FuzzCase
from proofs.obligation import Obligation, Outcome
from proofs.records import FuzzWitness
from proofs.results import Verdict
from proofs.smt.userprops import monitor
from spec.configs import Config, Selected
from spec.params import Params
from spec.pipeline import Pipeline, pipeline
from spec.propfile import PropertyFile, UserProperty
from spec.rules import Const, Select, State
from spec.supervisor import controller

#: The property kinds that are run-time requirements (a ``reach`` is about some input, not every tick).
RUN_TIME = ("never", "command")


def _never_monitor(pipe: Pipeline, pf: PropertyFile, p: UserProperty, config: Config) -> Pipeline:
    """``pipe`` commanding (1, 0) where the premise holds in one of ``p``'s states, else (0, 0)."""
    when = pf.premise(p.id, controller(config.variant), config.params)
    states = {State(s) for s in p.states}
    one, zero = Const(1.0), Const(0.0)
    commands = tuple(replace(c, v=Select(when, one, zero) if c.state in states else zero, omega=zero) for c in pipe.commands)
    return replace(pipe, commands=commands)


def _monitor(pf: PropertyFile, p: UserProperty, config: Config) -> CompiledPipeline:
    pipe = pipeline(config.variant, config.params, config.law, config.policy)
    if p.kind == "command":
        (user,) = [u for u in pf.commands(controller(config.variant), config.params) if u.id == p.id]
        return compile_pipeline(monitor(pipe, user), config.params)
    return compile_pipeline(_never_monitor(pipe, pf, p, config), config.params)


def violations(compiled: CompiledPipeline, episode: Episode, goal: Sequence[float]) -> np.ndarray:
    """Per control period of ``episode``: whether the monitor flags it (premise held, requirement broken).

    A stateful controller's monitor runs the ticks in order from the initial memory: its memory
    slots are the controller's own (only the commands differ), so each tick's memory is the one the
    controller decided from."""
    n = episode.ticks
    if n == 0:
        return np.zeros(0, dtype=bool)
    polar = [goal_polar_scalar(tuple(episode.poses[k]), goal) for k in range(n)]
    rho, xi = np.array([r for r, _ in polar]), np.array([x for _, x in polar])
    readings = np.asarray(episode.readings[:n], dtype=float)
    if not compiled.pipeline.memory:
        with np.errstate(all="ignore"):
            run = compiled.batch(readings, rho, xi)
        return np.asarray(run.v_mps == 1.0)
    out = np.zeros(n, dtype=bool)
    memory = compiled.initial_memory
    for k in range(n):
        step = compiled.run(readings[k].tolist(), float(rho[k]), float(xi[k]), memory)
        out[k], memory = step.v_mps == 1.0, step.memory
    return out


def _property(pf: PropertyFile, p: UserProperty, config: Config) -> Property:
    compiled = _monitor(pf, p, config)
    # The campaign asks robustness(episode, feasible, case) and then fails(episode, feasible) of
    # each episode; the first has the goal, so it judges the ticks and the second reads its answer.
    last: dict[str, object] = {}

    def robustness(episode: Episode, feasible: bool | None, case: FuzzCase, params: Params) -> float:
        bad = violations(compiled, episode, case.goal)
        last.update(episode=episode, bad=bad)  # the episode held, so the identity test below is sound
        return 1.0 if not len(bad) else 1.0 - float(bad.mean())

    def fails(episode: Episode, feasible: bool | None) -> bool:
        assert last.get("episode") is episode, "robustness() judges each episode first"
        bad = last["bad"]
        assert isinstance(bad, np.ndarray)
        return bool(bad.any())

    return Property(p.id, p.statement, False, fails, robustness)


def _check(
    pf: PropertyFile, pid: str, config: Config, sensor: str, examples: int, seed: int, save_dir: str | None, budget_s: float
) -> Outcome:
    (p,) = [q for q in pf.properties if q.id == pid]
    prop = _property(pf, p, config)
    out = run_campaign(prop, config, sensor, examples=examples, seed=seed, budget_s=budget_s, save_dir=save_dir)
    if out.verdict is Verdict.not_refuted:
        return replace(out, message=f"every control period monitored: {out.message}")
    if out.verdict is not Verdict.refuted or not isinstance(out.witness, FuzzWitness):
        return out
    return replace(out, message=f"the property is broken on some control period of the episode: {out.message}")


def obligations(
    selected: Sequence[Selected], pf: PropertyFile, *, examples: int, seed: int, sensors: Sequence[str], save_dir: str | None
) -> list[Obligation]:
    """One campaign ``<ID>-SIM-<SENSOR>`` per run-time property of ``pf``, configuration and sonar model."""
    return [
        Obligation(
            id=f"{p.id}-SIM-{sensor.upper()}",
            kind="fuzz",
            statement=f"{p.statement} On every control period of every generated episode (user property, {pf.origin}; "
            f"sonar model {sensor}).",
            role=sel.role,
            variant=sel.config.name,
            check=partial(_check, pf, p.id, sel.config, sensor, examples, seed, save_dir),
            stage="fuzz",
        )
        for sel in selected
        for sensor in sensors
        for p in pf.properties
        if p.kind in RUN_TIME
    ]


__all__ = ["RUN_TIME", "obligations", "violations"]
