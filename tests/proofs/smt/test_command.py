"""The command-level properties over (v, omega): decided on the whole pipeline, never vacuous, and
each of issue 10's five controller bugs makes ``prove --variant corrected`` fail on one of them."""

from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path

import pytest

from proofs.cli import main
from proofs.records import SmtDetails, SmtWitness
from proofs.results import Verdict
from proofs.smt import obligations
from proofs.smt.command import decide_command
from proofs.smt.judge import reference_distance, threshold_reading
from proofs.smt.prove import decide
from spec.commands import BY_ID, CATALOGUE
from spec.configs import CONFIGS, select
from spec.params import Params
from spec.pipeline import Command, Pipeline, pipeline
from spec.properties import BY_ID as SUP_BY_ID
from spec.properties import MOTION
from spec.rules import Abs, Bearing, Branch, Cmp, Const, Leaf, Mul, Neg, Select, State
from spec.substitution import substituted
from spec.supervisor import supervisor_tree
from tests.proofs.smt.mutants import BUGS, Mutant, gamma_for_xi, inf_valid, mu_wrong_region, over_read_d0

CORRECTED = CONFIGS["corrected"]
BUDGET_S = 60.0


def _shipped() -> Pipeline:
    c = CORRECTED
    return pipeline(c.variant, c.params, c.law, c.policy)


def _command(original: Pipeline, state: State, v: object = None, omega: object = None) -> Pipeline:
    cmd = original.command(state)
    new = Command(state, cmd.v if v is None else v, cmd.omega if omega is None else omega)  # type: ignore[arg-type]
    return dataclasses.replace(original, commands=tuple(new if c.state is state else c for c in original.commands))


def _pause_moves(p: Pipeline, params: Params) -> Pipeline:
    return _command(p, State.Pause, v=Const(0.1))


def _forward_doubled(p: Pipeline, params: Params) -> Pipeline:
    return _command(p, State.Forward, v=Mul(p.command(State.Forward).v, Const(2.0)))


def _forward_infinite(p: Pipeline, params: Params) -> Pipeline:
    return _command(p, State.Forward, omega=Mul(p.command(State.Forward).omega, Const(math.inf)))


def _turns_swapped(p: Pipeline, params: Params) -> Pipeline:
    left, right = p.command(State.TurnLeft), p.command(State.TurnRight)
    return _command(_command(p, State.TurnLeft, left.v, right.omega), State.TurnRight, right.v, left.omega)


def _forward_reversed(p: Pipeline, params: Params) -> Pipeline:
    return _command(p, State.Forward, v=Neg(p.command(State.Forward).v))


def _reverses_without_bearing(p: Pipeline, params: Params) -> Pipeline:
    fwd = p.command(State.Forward)  # the defect the shipped corrected had: full reverse on a NaN xi
    return _command(p, State.Forward, v=Select(Cmp("<", Abs(Bearing()), Const(math.inf)), fwd.v, Const(-0.3)))


#: A deliberately broken pipeline per command-level property.
BROKEN: dict[str, Mutant] = {
    "CMD-NO-FORWARD-IN-ZONE": over_read_d0,
    "CMD-INVALID-STOP": inf_valid,
    "CMD-PAUSE-STOP": _pause_moves,
    "CMD-INVALID-GOAL-STOP": _reverses_without_bearing,
    "CMD-BOUNDED": _forward_doubled,
    "CMD-FINITE": _forward_infinite,
    "CMD-SPEED-SCALES": mu_wrong_region,
    "CMD-TURN-TOWARD-OPEN": _turns_swapped,
    "CMD-GOAL-HEADING": gamma_for_xi,
    "CMD-NO-REVERSE-WHEN-CLEAR": _forward_reversed,
}


def test_every_command_property_has_a_broken_pipeline() -> None:
    """The non-vacuity table below covers the whole command-level catalogue."""
    assert set(BROKEN) == {p.id for p in CATALOGUE}


@pytest.mark.parametrize("pid", sorted(BROKEN))
def test_a_broken_pipeline_refutes_the_property_with_a_replayed_witness(pid: str) -> None:
    """Each command-level property is refuted on a pipeline broken for it, by a witness that replays."""
    params = CORRECTED.params
    out = decide_command(BY_ID[pid], BROKEN[pid](_shipped(), params), params, BUDGET_S)
    assert out.verdict is Verdict.refuted, out.message
    assert isinstance(out.witness, SmtWitness) and out.witness.command is not None
    assert out.witness.command.violated_by


def test_a_nan_goal_bearing_stops_the_shipped_corrected_controller() -> None:
    """The shipped corrected stops on a non-finite goal bearing (it reversed at full speed before the guard): proved."""
    out = decide_command(BY_ID["CMD-INVALID-GOAL-STOP"], _shipped(), CORRECTED.params, BUDGET_S)
    assert out.verdict is Verdict.proved, out.message


@pytest.mark.parametrize("pid", ["CMD-NO-FORWARD-IN-ZONE", "CMD-INVALID-STOP", "CMD-PAUSE-STOP"])
def test_the_restating_command_properties_are_proved_for_corrected(pid: str) -> None:
    """The fail-safe, zone and pause properties over the command are proved (unsat) for the shipped corrected pipeline."""
    out = decide_command(BY_ID[pid], _shipped(), CORRECTED.params, BUDGET_S)
    assert out.verdict is Verdict.proved, out.message


def test_command_details_carry_the_restates_label() -> None:
    """A command-level result's details say whether the property only restates a rule."""
    out = decide_command(BY_ID["CMD-PAUSE-STOP"], _shipped(), CORRECTED.params, BUDGET_S)
    assert isinstance(out.details, SmtDetails) and out.details.claim == "restates" and out.details.claim_reason


def test_prove_registers_every_command_property_per_configuration() -> None:
    """``prove`` runs one CMD-* obligation per command-level property and configuration by default."""
    ids = {(o.id, o.variant) for o in obligations(select("all"))}
    assert {(p.id, v) for p in CATALOGUE for v in CONFIGS} <= ids


def test_threshold_reading_is_where_the_reference_echo_reaches_the_distance() -> None:
    """threshold_reading is the smallest reading whose Eq. 5 echo distance reaches the given distance."""
    params = CORRECTED.params
    for i in range(len(params.sensors)):
        t = threshold_reading(params, i, 0.4)
        assert reference_distance(params, i, t) >= 0.4 > reference_distance(params, i, math.nextafter(t, 0.0))


@pytest.mark.parametrize("pid", ["SUP-PAUSE-ZONE", "SUP-PAUSE-GOAL", "SUP-INVALID-PAUSE", "SUP-FLOAT-NAN"])
def test_a_first_rule_restating_label_is_implied_by_the_first_rule_alone(pid: str) -> None:
    """A SUP property z3 labels as restating the guard or first rule holds whatever the tree below the first rule."""
    prop = SUP_BY_ID[pid]
    params = CORRECTED.params
    tree = supervisor_tree("corrected", params)
    labelled = decide(prop, tree, params, BUDGET_S).details
    assert isinstance(labelled, SmtDetails) and labelled.claim == "restates"
    assert isinstance(tree, Branch) and isinstance(tree.else_, Branch)
    first = tree.else_
    for state in MOTION:
        skeleton = Branch(tree.cond, tree.then, Branch(first.cond, first.then, Leaf(state)))
        assert decide(prop, skeleton, params, BUDGET_S).verdict is Verdict.proved, (pid, state)


def _prove(argv: list[str], out: Path) -> tuple[int, dict[str, dict[str, object]]]:
    code = main(["prove", "--variant", "corrected", *argv, "--json", str(out)])
    data = json.loads(out.read_text())
    return code, {o["id"]: o for o in data["obligations"]}


@pytest.mark.slow
def test_without_a_bug_prove_refutes_none_of_the_properties_the_bugs_break(tmp_path: Path) -> None:
    """On the shipped corrected pipeline, none of the properties the five bugs break is refuted."""
    ids = sorted({pid for _, pid in BUGS.values()})
    _, results = _prove(["--only", *ids], tmp_path / "results.json")
    assert set(results) == set(ids)
    assert all(r["verdict"] != "refuted" for r in results.values()), results


@pytest.mark.parametrize("bug", sorted(BUGS))
def test_a_controller_bug_below_the_tree_makes_prove_fail_with_a_replayed_witness(bug: str, tmp_path: Path) -> None:
    """Each of issue 10's five bugs, put into the pipeline IR, makes prove exit 1 with a replayed witness naming the property."""
    mutant, pid = BUGS[bug]
    with substituted("corrected", lambda original, params, law, policy: mutant(original, params)):
        code, results = _prove(["--only", pid], tmp_path / "results.json")
    assert code == 1
    r = results[pid]
    assert r["verdict"] == "refuted", r["message"]
    witness = r["witness"]
    assert isinstance(witness, dict) and witness["command"]["violated_by"]


def test_the_cases_of_a_formula_are_equivalent_to_it() -> None:
    """The disjunction of a formula's If cases is equivalent to the formula (z3 proves it)."""
    import z3

    from proofs.smt.command import cases

    x, y = z3.FPs("x y", z3.Float64())
    bound = z3.FPVal(0.3, z3.Float64())
    v = z3.If(z3.fpLEQ(z3.fpAbs(x), bound), x, z3.If(z3.fpGT(x, y), bound, y))
    e = z3.Or(z3.fpGT(v, y), z3.fpIsNaN(v))
    split = cases(e)
    assert split is not None and len(split) > 1
    s = z3.Solver()
    s.add(z3.Not(e == z3.Or([z3.And(*c) for c in split])))
    assert s.check() == z3.unsat


def test_a_limited_command_never_needs_the_solver_for_its_bound() -> None:
    """Every case of |limited(x)| > bound is false to z3's simplifier: no case is left to ask."""
    import z3

    from proofs.smt.command import cases

    x = z3.FP("x", z3.Float64())
    b = z3.FPVal(0.3, z3.Float64())
    limited = z3.If(
        z3.fpLEQ(z3.fpAbs(x), b),
        x,
        z3.If(
            z3.fpLT(z3.fpAbs(x), z3.fpPlusInfinity(z3.Float64())),
            z3.If(z3.fpGT(x, z3.FPVal(0.0, z3.Float64())), b, -b),
            z3.FPVal(0.0, z3.Float64()),
        ),
    )
    assert cases(z3.Not(z3.fpLEQ(z3.fpAbs(limited), b))) == []
