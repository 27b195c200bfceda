"""Questions whose witness is the proof (reach, coverage) ask first for a real model clear of every threshold."""

from __future__ import annotations

from pathlib import Path

import navproof
from proofs.smt.budget import Budget
from proofs.smt.claims import reaches, takes
from proofs.smt.prove import encodings
from proofs.smt.solve import ABSENT, CLEAR_M, FOUND, _ask_one, ask_witness
from spec.params import CORRECTED, Params, load_params
from spec.properties import BY_ID
from spec.rules import State, Tree
from spec.supervisor import supervisor_tree

RING = Path(navproof.__file__).with_name("examples") / "ring360"


def _ring() -> tuple[Tree, Params]:
    navproof.load_controller(RING / "tree.toml")
    params = load_params(RING / "robot.toml", CORRECTED)
    return supervisor_tree("ring360", params), params


def test_the_16_sonar_forward_leaf_is_reached_in_real_arithmetic() -> None:
    """The ring's Forward is reached by a real model that replays, with no IEEE search (that took minutes)."""
    tree, params = _ring()
    a = ask_witness(reaches(tree, State.Forward), encodings(BY_ID["SUP-REACH-FORWARD"], params), Budget(60.0))
    assert a.status == FOUND and a.semantics == "real"


def test_a_leaf_that_needs_an_equality_is_still_reached() -> None:
    """The ring's Backward under DL == DR has no clear witness; the ordinary question still reaches it."""
    tree, params = _ring()
    encs = encodings(BY_ID["SUP-BRANCH-COVERAGE"], params)
    question = takes(tree, "EEETEE")
    real = next(e for e in encs if e.semantics == "real")
    assert _ask_one(question, real, Budget(60.0), CLEAR_M).status == ABSENT
    answer = ask_witness(question, encs, Budget(60.0))
    assert answer.status == FOUND and answer.witness is not None and question.shows(answer.witness)
