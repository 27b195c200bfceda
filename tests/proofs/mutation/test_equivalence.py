"""Equivalence by proof: an equivalent mutant is proved so, a different one gets a replaying witness."""

from __future__ import annotations

from dataclasses import replace

from proofs.mutation import find
from proofs.mutation.equivalence import DIFFERENT, EQUIVALENT, equivalence, replay
from spec.configs import CONFIGS
from spec.pipeline import Pipeline, pipeline

CFG = CONFIGS["corrected"]
ORIGINAL = pipeline(CFG.variant, CFG.params, CFG.law, CFG.policy)


def _with_slip(operator: str, path: str, description: str) -> Pipeline:
    return replace(ORIGINAL, tree=find(ORIGINAL.tree, CFG.params, operator, path, description).tree)


def test_redundant_term_is_proved_equivalent() -> None:
    """Dropping D^L >= oP1 from "both sides open" changes nothing: a side below oP1 never wins D^R > D^L there."""
    # In the blocked branch, "both open" leads to the wider side; with D^L < oP1 <= D^R the wider
    # side is the right, exactly what "only the right is open" chooses.
    mutant = _with_slip("drop-term", "EEE", "drop (DL >= oP1)")
    assert equivalence(ORIGINAL, mutant, CFG.params, 120.0).status == EQUIVALENT


def test_leaf_swap_gets_a_replaying_witness() -> None:
    """Backing up turned into a left turn is different, and the witness decides differently on both compiled pipelines."""
    mutant = _with_slip("leaf-state", "EEEEEE", "Backward -> TurnLeft")
    got = equivalence(ORIGINAL, mutant, CFG.params, 120.0)
    w = got.witness
    assert got.status == DIFFERENT and w is not None and (w.original.state, w.mutant.state) == ("Backward", "TurnLeft")
    assert replay(ORIGINAL, mutant, CFG.params, w.ranges_m, w.rho_m, w.xi_rad) == w
