"""Mutant generation: counts, stable ids and the substitution each mutant installs."""

from __future__ import annotations

from collections import Counter

from proofs.mutation import mutants
from proofs.mutation.mutant import pipeline_mutants
from spec.configs import CONFIGS
from spec.params import CORRECTED
from spec.pipeline import pipeline
from spec.rules import Branch, Dist, Leaf, Param, State, lt

CFG = CONFIGS["corrected"]
SMALL = Branch(lt(Dist(0), Param("op1_m")), Leaf(State.Pause), Leaf(State.Forward))


def test_small_tree_has_the_expected_mutants() -> None:
    """if D0 < oP1 then Pause else Forward has 33 one-slip mutants, by operator as counted by hand."""
    # The branch: swap (1), bypass to either side (2); its comparison: 3 other operators, oP1
    # confused with 5 other thresholds, oP1 nudged up and down (2); each leaf to 5 other states
    # (10); every Pause or Forward leaf relabelled to one of 5 other states (10).
    expected = {
        "swap-branches": 1,
        "bypass-branch": 2,
        "cmp-op": 3,
        "swap-param": 5,
        "shift-param": 2,
        "leaf-state": 10,
        "remove-state": 10,
    }
    assert Counter(m.operator for m in mutants(SMALL, CORRECTED)) == expected


def test_pipeline_mutant_ids_are_unique_and_stable() -> None:
    """Every mutant of corrected's pipeline has its own id, and a second generation gives the same ids."""
    original = pipeline(CFG.variant, CFG.params, CFG.law, CFG.policy)
    first = [m.id for m in pipeline_mutants(CFG.variant, original, CFG.params, CFG.law, CFG.policy, ("tree",))]
    again = [m.id for m in pipeline_mutants(CFG.variant, original, CFG.params, CFG.law, CFG.policy, ("tree",))]
    assert len(set(first)) == len(first) and first == again


def test_tree_mutant_applies_under_any_law() -> None:
    """A tree slip is seen by a consumer asking for another velocity law (the tree is shared); a command slip is not."""
    original = pipeline(CFG.variant, CFG.params, CFG.law, CFG.policy)
    ms = pipeline_mutants(CFG.variant, original, CFG.params, CFG.law, CFG.policy)
    tree_slip = next(m for m in ms if m.layer == "tree")
    law_slip = next(m for m in ms if m.part == "command")
    other = pipeline(CFG.variant, CFG.params, "eq16", CFG.policy)
    assert tree_slip.apply(other, CFG.params, "eq16", CFG.policy).tree == tree_slip.mutated.tree
    assert law_slip.apply(other, CFG.params, "eq16", CFG.policy) == other


def test_pipeline_layer_reaches_every_part() -> None:
    """Below the tree there are slips in every Eq. 5 distance, in the commands and in the sensor table."""
    original = pipeline(CFG.variant, CFG.params, CFG.law, CFG.policy)
    parts = {m.part for m in pipeline_mutants(CFG.variant, original, CFG.params, CFG.law, CFG.policy, ("pipeline",))}
    assert parts == {*(f"distance[{i}]" for i in range(len(CFG.params.sensors))), "command", "params"}
