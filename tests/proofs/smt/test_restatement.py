"""z3's label of a supervisor property: it restates a rule when one leaf decides every claim's premise."""

from __future__ import annotations

from proofs.smt.budget import Budget
from proofs.smt.restatement import label
from spec.configs import CONFIGS
from spec.properties import BY_ID
from spec.supervisor import supervisor_tree

CFG = CONFIGS["corrected"]
TREE = supervisor_tree(CFG.variant, CFG.params)


def test_the_security_zone_property_restates_the_first_rule() -> None:
    """Every input with an echo inside R + D_s reaches corrected's first Pause leaf (ET): SUP-PAUSE-ZONE restates it."""
    got = label(BY_ID["SUP-PAUSE-ZONE"], TREE, CFG.params, Budget(60.0))
    assert got.claim == "restates" and set(got.restated) == {"pause", "never-forward"} and "ET (Pause)" in got.reason


def test_the_forward_rectangle_property_is_a_consequence() -> None:
    """Inputs whose forward rectangle is not free reach more than one leaf of corrected: SUP-FORWARD-CLEAR is a consequence."""
    got = label(BY_ID["SUP-FORWARD-CLEAR"], TREE, CFG.params, Budget(60.0))
    assert got.claim == "consequence" and got.restated == () and got.reason.count("(") >= 2


def test_a_parametric_property_keys_its_lifted_claims() -> None:
    """SUP-PARAMETRIC's restated questions carry the lifted property's id, as its refutations do."""
    got = label(BY_ID["SUP-PARAMETRIC"], TREE, CFG.params, Budget(60.0))
    assert "SUP-PAUSE-ZONE/pause" in got.restated and not any(k.startswith("SUP-FORWARD-CLEAR/") for k in got.restated)
