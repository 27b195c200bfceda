"""Witness margins: every refutation reports its distance to the nearest threshold, exact and in
doubles; the solver is asked for a wide one; a knife-edge witness is reported only when forced."""

from __future__ import annotations

from collections.abc import Callable

import pytest

from proofs.obligation import Outcome
from proofs.records import SmtWitness
from proofs.results import Verdict
from proofs.smt.margin import KNIFE_EDGE_M, measure
from proofs.smt.prove import decide
from proofs.smt.replay import Witness
from spec.configs import CONFIGS
from spec.params import CORRECTED, PAPER
from spec.properties import BY_ID
from spec.regions import regions
from spec.rules import And, Branch, Cmp, Const, Leaf, Memory, State, Tree
from spec.supervisor import guard, quantities, supervisor_tree
from tests.proofs.smt.oracle import shows_violation
from tests.proofs.smt.test_verdicts import UNIVERSAL_REFUTATIONS

Get = Callable[[str, str], Outcome]


def _witness(out: Outcome) -> SmtWitness:
    w = out.witness
    assert isinstance(w, SmtWitness) and w.inputs is not None and w.margin is not None
    return w


#: Refutations at the configuration's own parameters (SUP-PARAMETRIC's margin depends on the
#: parameters its relaxed encoding chooses, so it is only held to an honest knife-edge mark).
FIXED = [(v, i) for v, i in UNIVERSAL_REFUTATIONS if i != "SUP-PARAMETRIC" and v in ("printed", "prose")]


@pytest.mark.parametrize(("variant", "pid"), FIXED, ids=[f"{v}-{i}" for v, i in FIXED])
def test_refutation_keeps_a_centimetre(outcome: Get, variant: str, pid: str) -> None:
    """Every fixed-parameter refutation of the paper's variants has a witness 1 cm or more from every threshold."""
    m = _witness(outcome(pid, variant)).margin
    assert m is not None and not m.knife_edge and m.exact_m >= 0.01 and m.double_m >= 0.01


@pytest.mark.parametrize("variant", ["printed", "prose"])
def test_parametric_margin_is_marked_honestly(outcome: Get, variant: str) -> None:
    """SUP-PARAMETRIC's witness is marked knife-edge exactly when its exact margin is below 1 mm."""
    m = _witness(outcome("SUP-PARAMETRIC", variant)).margin
    assert m is not None and m.knife_edge == (m.exact_m < KNIFE_EDGE_M)


@pytest.mark.parametrize(("variant", "pid"), UNIVERSAL_REFUTATIONS, ids=[f"{v}-{i}" for v, i in UNIVERSAL_REFUTATIONS])
def test_margin_witness_replays_with_its_margin(outcome: Get, variant: str, pid: str) -> None:
    """A margin witness replays the violation, and measuring it again gives at least the reported margin."""
    cfg = CONFIGS[variant]
    w = _witness(outcome(pid, variant))
    assert w.inputs is not None and w.margin is not None
    tree = supervisor_tree(cfg.variant, cfg.params)
    assert shows_violation(pid, tree, cfg.params, w)
    params = cfg.params.replace(**{c.name: float(c.value) for c in w.inputs.params})  # type: ignore[arg-type]
    again = measure(tree, Witness(w.inputs.ranges_m, w.inputs.rho_m, params, memory=w.inputs.memory), BY_ID[pid].kind == "mirror")
    assert again[0] >= w.margin.exact_m and again[1] >= w.margin.double_m


def test_only_refutation_on_a_tie_is_knife_edge() -> None:
    """A tree that moves forward only on the exact tie D^L = D^R is refuted by a knife-edge witness, marked so in
    the record, its one-line form and the message."""
    q = quantities(regions(PAPER))
    tie = Branch(And((Cmp(">=", q.DL, q.DR), Cmp("<=", q.DL, q.DR))), Leaf(State.Forward), Leaf(State.Pause))
    out = decide(BY_ID["SUP-PAUSE-ZONE"], guard(tie, len(PAPER.sensors)), PAPER, 60.0)
    w = _witness(out)
    assert out.verdict is Verdict.refuted and w.margin is not None and w.margin.knife_edge
    assert w.margin.exact_m < KNIFE_EDGE_M and w.margin.note
    assert "KNIFE-EDGE" in w.line() and "knife-edge" in out.message


def test_first_witness_margin_is_recorded(outcome: Get) -> None:
    """The margin record keeps the first witness's exact margin beside the one reported, which is never smaller."""
    m = _witness(outcome("SUP-TOTAL", "prose")).margin
    assert m is not None and m.exact_m >= m.first_exact_m


def _latched_left() -> Tree:
    """A stateful tree that turns left exactly when its latch says left and D^L >= oP1."""
    q = quantities(regions(CORRECTED))
    side = Memory(0, "side", 0.0, (-1.0, 0.0, 1.0), (1.0, 0.0, -1.0))
    rule = Branch(And((Cmp(">", side, Const(0.0)), Cmp(">=", q.DL, q.op1))), Leaf(State.TurnLeft), Leaf(State.Pause))
    return guard(rule, len(CORRECTED.sensors))


def test_memory_comparison_is_no_threshold() -> None:
    """A comparison of remembered values with a constant (side > 0 at side = 0) does not set a witness's margin."""
    w = Witness((1.0,) * len(CORRECTED.sensors), 3.0, CORRECTED, memory=(0.0,))
    exact, double, nearest = measure(_latched_left(), w)
    assert exact > 0.5 and double > 0.5 and nearest == "DL >= oP1"


def test_latched_refutation_keeps_its_memory_and_a_margin() -> None:
    """A refutation only a latched memory reaches is reported with that memory, 1 cm or more from every threshold."""
    out = decide(BY_ID["SUP-TURN-MORE-OPEN"], _latched_left(), CORRECTED, 60.0)
    w = _witness(out)
    assert out.verdict is Verdict.refuted and w.inputs is not None and w.inputs.memory == (1.0,)
    assert w.margin is not None and not w.margin.knife_edge and w.margin.exact_m >= 0.01
