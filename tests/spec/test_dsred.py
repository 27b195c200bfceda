"""The run-time D_s reduction (spec.dsred): when it is in force and what it changes."""

from __future__ import annotations

import pytest

from nav_impl.controller import Controller
from spec.configs import CONFIGS
from spec.derived import eq5_constants, eq5_readings, param_values
from spec.dsred import in_force
from spec.errors import ParameterError
from spec.params import PAPER, PAPER_DSRED, Params
from spec.rules import State
from spec.supervisor import variant_tree, written_tree


def _readings(params: Params, distances: list[float]) -> list[float]:
    """Raw readings whose Eq. 5 distances are ``distances``."""
    k, c = eq5_constants(params)
    out = []
    for i, d in enumerate(distances):
        pair = eq5_readings(k[i], c[i], d)
        assert pair is not None
        out.append(pair[1])
    return out


#: Walls 0.27 m from the centre on both sides (sonars 0 and 7), the way ahead open: a passage.
_PASSAGE = [0.27, 3.9, 3.9, 3.9, 3.9, 3.9, 3.9, 0.27]


def test_no_reduction_by_default() -> None:
    """Without a passage width the written tree is the variant's tree under the guard alone."""
    assert not in_force(PAPER)
    assert written_tree("prose", PAPER).else_ == variant_tree("prose", PAPER)


def test_open_value_below_reduced_is_rejected() -> None:
    """A reduction whose open D_s is below the reduced one is a parameter error."""
    with pytest.raises(ParameterError, match="open_security_distance_m"):
        in_force(PAPER.replace(passage_width_m=0.64, open_security_distance_m=0.0, security_distance_m=0.01))


def test_open_values_are_derived_at_the_open_distance() -> None:
    """oP1 and oP2 outside a passage are the paper configuration's (D_s = 0.1 m)."""
    v, paper = param_values(PAPER_DSRED), param_values(PAPER)
    assert (v["op1_open_m"], v["op2_open_m"]) == (paper["op1_m"], paper["op2_m"])


def test_passage_reading_moves_where_unreduced_pauses() -> None:
    """Side echoes at 0.27 m with the front open pause corrected at the paper's D_s, not corrected-dsred."""
    cfg = CONFIGS["corrected-dsred"]
    reduced = Controller(cfg.variant, cfg.params, law=cfg.law, policy_name=cfg.policy)
    unreduced = Controller(cfg.variant, PAPER, law=cfg.law, policy_name=cfg.policy)
    assert unreduced.decide(_readings(PAPER, _PASSAGE), 3.0).state is State.Pause
    assert reduced.decide(_readings(PAPER, _PASSAGE), 3.0).state is not State.Pause


def test_one_sided_passage_moves() -> None:
    """A side echo at 0.27 m, the other side at 1 m and the centre farther (a doorway's edge) is a
    passage: no Pause."""
    cfg = CONFIGS["corrected-dsred"]
    ctl = Controller(cfg.variant, cfg.params, law=cfg.law, policy_name=cfg.policy)
    one_side = [0.27, 3.9, 3.9, 3.9, 3.9, 3.9, 1.0, 1.0]
    assert ctl.decide(_readings(PAPER, one_side), 3.0).state is not State.Pause


def test_outside_a_passage_the_open_distance_pauses() -> None:
    """A side echo at 0.27 m with the centre no farther is no passage: pause as at D_s = 0.1 m."""
    cfg = CONFIGS["corrected-dsred"]
    ctl = Controller(cfg.variant, cfg.params, law=cfg.law, policy_name=cfg.policy)
    blocked = [0.27, 3.9, 3.9, 0.27, 3.9, 3.9, 3.9, 3.9]
    assert ctl.decide(_readings(PAPER, blocked), 3.0).state is State.Pause


def test_open_tree_names_only_open_parameters() -> None:
    """The tree outside a passage compares with no reduced D_s, oP1 or oP2."""
    tree = written_tree("prose", PAPER_DSRED).else_
    assert "Param(name='security_distance_m')" not in repr(tree.else_)
    assert "Param(name='op1_m')" not in repr(tree.else_)
    assert "Param(name='op1_open_m')" in repr(tree.else_)
