"""Non-vacuity: for every property the corrected tree proves, a one-slip mutant of it is refuted."""

from __future__ import annotations

import numpy as np
import pytest

from nav_impl.compile import compile_tree
from proofs.fuzz.strategies import random_batch
from proofs.mutation import OPERATORS, find, mutants
from proofs.records import SmtDetails, SmtWitness
from proofs.results import Verdict
from proofs.smt.prove import decide
from spec.params import CORRECTED
from spec.properties import BY_ID, CATALOGUE
from spec.rules import State
from spec.supervisor import supervisor_tree
from tests.proofs.smt.oracle import shows_violation

TREE = supervisor_tree("corrected", CORRECTED)
BUDGET_S = 120.0

#: Property -> the slip that breaks it: (operator, node path, text in the mutant's description).
BREAKS = {
    "SUP-PAUSE-ZONE": ("drop-term", "E", "drop (Dmin < R + D_s)"),
    "SUP-PAUSE-GOAL": ("cmp-op", "E", "rho > rho_tol -> > becomes >="),
    "SUP-PAUSE-CAUSE": ("leaf-state", "EETE", "Forward -> Pause"),
    "SUP-TOTAL": ("leaf-state", "EEEEEE", "Backward -> NoRule"),
    "SUP-BRANCH-COVERAGE": ("cmp-op", "EEETE", "> becomes <"),
    "SUP-FORWARD-CLEAR": ("leaf-state", "EEEEEE", "Backward -> Forward"),
    "SUP-NO-TURN-INTO-BLOCKED": ("leaf-state", "EEEEET", "TurnRight -> TurnLeft"),
    "SUP-TURN-OPEN-SIDE": ("leaf-state", "EEEEEE", "Backward -> TurnLeft"),
    "SUP-TURN-MORE-OPEN": ("leaf-state", "EEETT", "TurnRight -> TurnLeft"),
    "SUP-BACKWARD-BLOCKED": ("leaf-state", "EETE", "Forward -> Backward"),
    "SUP-MIRROR": ("cmp-op", "EEET", "> becomes >="),
    "SUP-PARAMETRIC": ("swap-param", "E", "-> rho > R"),  # safe while R >= rho_tol, as at CORRECTED
    "SUP-FLOAT-NAN": ("bypass-branch", "", "else kept"),
    "SUP-INVALID-PAUSE": ("bypass-branch", "", "else kept"),
    "SUP-INVALID-GOAL": ("drop-term", "E", "drop (!(rho > rho_tol))"),
    **{
        f"SUP-REACH-{s.value.upper()}": (
            "remove-state",
            "",
            f"every {s.value} leaf -> {'Backward' if s is State.Pause else 'Pause'}",
        )
        for s in (State.Pause, State.Forward, State.TurnLeft, State.TurnRight, State.Backward)
    },
}


def test_every_property_has_a_breaking_slip() -> None:
    """The table names a breaking mutant for every catalogue property."""
    assert set(BREAKS) == {p.id for p in CATALOGUE}


@pytest.mark.parametrize("pid", [p.id for p in CATALOGUE if p.kind not in ("reach", "coverage")])
def test_safety_mutant_refuted_with_replaying_witness(pid: str) -> None:
    """The slip that breaks a universal property is refuted, and its witness shows the violation on both forms."""
    m = find(TREE, CORRECTED, *BREAKS[pid])
    out = decide(BY_ID[pid], m.tree, CORRECTED, BUDGET_S)
    assert out.verdict is Verdict.refuted and isinstance(out.witness, SmtWitness), out.message
    assert shows_violation(pid, m.tree, CORRECTED, out.witness)


@pytest.mark.parametrize("pid", [p.id for p in CATALOGUE if p.kind == "reach"])
def test_reach_mutant_refuted_and_never_seen(pid: str) -> None:
    """Removing every leaf of a state makes SUP-REACH of it refuted, and no sampled input reaches it."""
    m = find(TREE, CORRECTED, *BREAKS[pid])
    state = BY_ID[pid].state
    assert state is not None
    out = decide(BY_ID[pid], m.tree, CORRECTED, BUDGET_S)
    assert out.verdict is Verdict.refuted and out.witness == SmtWitness(unreachable_state=state.value)
    assert not np.any(compile_tree(m.tree, CORRECTED).batch_states(random_batch(CORRECTED, 5000, seed=5)) == state.code)


def test_coverage_mutant_lists_its_dead_leaf() -> None:
    """A contradictory comparison leaves a dead leaf, which coverage lists and no sampled input takes."""
    m = find(TREE, CORRECTED, *BREAKS["SUP-BRANCH-COVERAGE"])
    out = decide(BY_ID["SUP-BRANCH-COVERAGE"], m.tree, CORRECTED, BUDGET_S)
    assert out.verdict is Verdict.refuted and isinstance(out.details, SmtDetails) and out.details.dead_paths == ("EEETET",)
    c = compile_tree(m.tree, CORRECTED)
    taken = {c.leaf_paths[i] for i in c.batch(random_batch(CORRECTED, 20_000, seed=6))}
    assert "EEETET" not in taken


def test_mutants_differ_from_the_tree() -> None:
    """Every mutant is a different tree from the one it was made from, and every operator is used."""
    ms = list(mutants(TREE, CORRECTED))
    assert all(m.tree != TREE for m in ms)
    assert {m.operator for m in ms} == set(OPERATORS)


def test_parametric_mutant_is_safe_at_the_configuration() -> None:
    """The slip that breaks SUP-PARAMETRIC (pause within R of the goal) still proves SUP-PAUSE-GOAL at the
    configuration's own parameters: only quantifying over the parameters exposes it."""
    m = find(TREE, CORRECTED, *BREAKS["SUP-PARAMETRIC"])
    assert decide(BY_ID["SUP-PAUSE-GOAL"], m.tree, CORRECTED, BUDGET_S).verdict is Verdict.proved
    w = decide(BY_ID["SUP-PARAMETRIC"], m.tree, CORRECTED, BUDGET_S).witness
    assert isinstance(w, SmtWitness) and w.behaviour is not None and w.inputs is not None
    radius = w.inputs.params["robot_radius_m"]
    assert w.behaviour.property == "SUP-PAUSE-GOAL" and isinstance(radius, float) and radius < CORRECTED.goal_tol_m
