"""The verdict matrix: navproof's variant proves its catalogue; the paper's variants fail where expected."""

from __future__ import annotations

from collections.abc import Callable

import pytest

from nav_impl.compile import compile_tree
from proofs.obligation import Outcome
from proofs.records import SmtDetails, SmtWitness
from proofs.results import Verdict
from spec.configs import CONFIGS
from spec.properties import BY_ID, CATALOGUE
from spec.regions import regions
from spec.rules import Leaf, State, leaves, nodes, subtree
from spec.supervisor import quantities, supervisor_tree
from tests.proofs.smt.oracle import forms, shows_violation

IDS = [p.id for p in CATALOGUE]

#: What the paper's variants get wrong, and nothing else: every other cell of the matrix is proved.
REFUTED = {
    "printed": {"SUP-NO-TURN-INTO-BLOCKED", "SUP-TURN-OPEN-SIDE", "SUP-TURN-MORE-OPEN", "SUP-MIRROR", "SUP-PARAMETRIC"},
    "prose": {"SUP-TOTAL", "SUP-BRANCH-COVERAGE", "SUP-MIRROR", "SUP-PARAMETRIC"},
    "corrected": set(),
    # The latched side mirrored with the world (Memory.mirror) keeps SUP-MIRROR; the latch decides
    # only where neither side is more open, so it keeps SUP-TURN-MORE-OPEN.
    "corrected-stateful": set(),
    # The stateful tree with the reduction, held at D_s_min: Backward still needs a blocked way ahead.
    "corrected-stateful-dsred": {"SUP-PAUSE-CAUSE", "SUP-PARAMETRIC", "SUP-BRANCH-COVERAGE"},
    # The D_s reduction held at D_s_min (README, "The run-time D_s reduction"); inside a passage
    # (a side nearer than w, the centre farther than both) two branches of the tree are dead.
    "corrected-dsred": {"SUP-PAUSE-CAUSE", "SUP-BACKWARD-BLOCKED", "SUP-PARAMETRIC", "SUP-BRANCH-COVERAGE"},
}
CELLS = [(v, i) for v in CONFIGS for i in IDS]

Get = Callable[[str, str], Outcome]


@pytest.mark.parametrize(("variant", "pid"), CELLS, ids=[f"{v}-{i}" for v, i in CELLS])
def test_matrix_cell(outcome: Get, variant: str, pid: str) -> None:
    """Each cell of the property x variant matrix has the expected verdict (refuted or proved)."""
    expected = Verdict.refuted if pid in REFUTED[variant] else Verdict.proved
    assert outcome(pid, variant).verdict is expected, outcome(pid, variant).message


UNIVERSAL_REFUTATIONS = [(v, i) for v, ids in REFUTED.items() for i in sorted(ids) if i != "SUP-BRANCH-COVERAGE"]


@pytest.mark.parametrize(("variant", "pid"), UNIVERSAL_REFUTATIONS, ids=[f"{v}-{i}" for v, i in UNIVERSAL_REFUTATIONS])
def test_refutation_witness_replays(outcome: Get, variant: str, pid: str) -> None:
    """Every refutation's witness is a sonar vector in [0, range_max] that shows the violation on both forms."""
    cfg = CONFIGS[variant]
    w = outcome(pid, variant).witness
    assert isinstance(w, SmtWitness) and w.inputs is not None and len(w.inputs.ranges_m) == len(cfg.params.sensors)
    assert all(0.0 <= x <= cfg.params.range_max_m for x in w.inputs.ranges_m) and w.inputs.rho_m >= 0.0
    assert shows_violation(pid, supervisor_tree(cfg.variant, cfg.params), cfg.params, w)


@pytest.mark.parametrize("variant", list(CONFIGS))
@pytest.mark.parametrize("state", [State.Pause, State.Forward, State.TurnLeft, State.TurnRight, State.Backward])
def test_reach_witness_replays(outcome: Get, variant: str, state: State) -> None:
    """Each SUP-REACH proof carries a realisable witness on which both forms choose that state."""
    cfg = CONFIGS[variant]
    w = outcome(f"SUP-REACH-{state.value.upper()}", variant).witness
    assert isinstance(w, SmtWitness) and w.inputs is not None
    assert all(0.0 <= x <= cfg.params.range_max_m for x in w.inputs.ranges_m)
    tree = supervisor_tree(cfg.variant, cfg.params)
    assert forms(tree, cfg.params, list(w.inputs.ranges_m), w.inputs.rho_m, w.inputs.memory) == (state, state)


@pytest.mark.parametrize("variant", list(CONFIGS))
def test_coverage_details_name_every_node(outcome: Get, variant: str) -> None:
    """Coverage details list every node path; each reachable one has a witness whose leaf lies below it."""
    cfg = CONFIGS[variant]
    tree = supervisor_tree(cfg.variant, cfg.params)
    details = outcome("SUP-BRANCH-COVERAGE", variant).details
    assert isinstance(details, SmtDetails) and {n.path for n in details.coverage} == {p for p, _ in nodes(tree)}
    c = compile_tree(tree, cfg.params)
    for n in details.coverage:
        if n.reachable:
            assert n.witness is not None
            mem = n.witness.memory
            leaf = c.scalar(list(n.witness.ranges_m), n.witness.rho_m, *((mem,) if mem else ()))
            assert c.leaf_paths[leaf].startswith(n.path), n.path
    assert details.dead_paths == tuple(n.path for n in details.coverage if n.reachable is False)


def test_prose_dead_branch_is_option1_right_turn(outcome: Get) -> None:
    """The prose's dead branch is Option 1's TurnRight (D^C < D-bar is below the security zone)."""
    cfg = CONFIGS["prose"]
    tree = supervisor_tree("prose", cfg.params)
    details = outcome("SUP-BRANCH-COVERAGE", "prose").details
    dead = subtree(tree, "EETTTET")
    assert isinstance(details, SmtDetails) and details.dead_paths == ("EETTTET",)
    assert isinstance(dead, Leaf) and dead.state is State.TurnRight


def test_guard_branch_is_covered_by_an_invalid_reading(outcome: Get) -> None:
    """The fail-safe branch is covered (in double semantics) by a vector with a NaN or infinite reading."""
    details = outcome("SUP-BRANCH-COVERAGE", "corrected").details
    info = details.node("T") if isinstance(details, SmtDetails) else None
    assert info is not None and info.reachable and info.semantics == "double" and info.witness is not None
    assert any(not (0.0 <= x < float("inf")) for x in info.witness.ranges_m)


def test_corrected_leaves_all_reachable(outcome: Get) -> None:
    """Every leaf of the corrected tree is reachable: no dead rule in navproof's own design."""
    tree = supervisor_tree("corrected", CONFIGS["corrected"].params)
    details = outcome("SUP-BRANCH-COVERAGE", "corrected").details
    assert isinstance(details, SmtDetails)
    assert all((n := details.node(p)) is not None and n.reachable for p, _ in leaves(tree))


def test_dead_coverage_witness_is_the_dead_paths(outcome: Get) -> None:
    """A refuted coverage's witness names exactly the dead paths its details list."""
    out = outcome("SUP-BRANCH-COVERAGE", "prose")
    assert isinstance(out.details, SmtDetails) and out.witness == SmtWitness(dead_paths=out.details.dead_paths)


def test_coverage_asks_one_question_per_leaf(outcome: Get) -> None:
    """Coverage details count one z3 question per leaf (branches are derived, not asked)."""
    tree = supervisor_tree("corrected", CONFIGS["corrected"].params)
    details = outcome("SUP-BRANCH-COVERAGE", "corrected").details
    assert isinstance(details, SmtDetails) and details.questions == len(list(leaves(tree)))


def test_mirror_witness_records_the_mirrored_state(outcome: Get) -> None:
    """The printed mirror refutation's behaviour names a mirrored state that is not its state's mirror."""
    w = outcome("SUP-MIRROR", "printed").witness
    assert isinstance(w, SmtWitness) and w.behaviour is not None
    assert State(w.behaviour.mirrored_state) is not State(w.behaviour.state).mirrored


def test_never_witness_records_the_violated_claim(outcome: Get) -> None:
    """A refuted safety claim's behaviour names the claim it violates, among the property's claims."""
    cfg = CONFIGS["printed"]
    w = outcome("SUP-NO-TURN-INTO-BLOCKED", "printed").witness
    claims = BY_ID["SUP-NO-TURN-INTO-BLOCKED"].claims
    assert isinstance(w, SmtWitness) and w.behaviour is not None and claims is not None
    labels = {c.label for c in claims(quantities(regions(cfg.params)), len(cfg.params.sensors))}
    assert w.behaviour.claim in labels
