"""The pipeline-substitution hook: every consumer of a variant sees the substitute, and only inside."""

from __future__ import annotations

import math
from dataclasses import replace

import pytest

from nav_impl.controller import Controller, compiled
from spec.configs import CONFIGS
from spec.errors import InputError
from spec.pipeline import Pipeline, pipeline
from spec.rules import Leaf, State
from spec.substitution import substituted
from spec.supervisor import supervisor_tree

CFG = CONFIGS["corrected"]
FREE = [4.0] * 8


def _always_back(original: Pipeline, params: object, law: str, policy: str) -> Pipeline:
    return replace(original, tree=Leaf(State.Backward))


def _decide() -> State:
    return Controller(CFG.variant, CFG.params, CFG.law, CFG.policy).decide(FREE, math.inf).state


def test_controller_runs_the_substitute_inside() -> None:
    """Inside the block the simulator's Controller decides with the substituted tree."""
    _decide()  # fill the compiled cache first: the substitution must clear it
    with substituted("corrected", _always_back):
        assert _decide() is State.Backward


def test_controller_runs_the_original_after() -> None:
    """After the block the Controller decides with the written tree again."""
    with substituted("corrected", _always_back):
        _decide()
    assert _decide() is State.Forward


def test_tree_builders_see_the_substitute() -> None:
    """supervisor_tree, pipeline and the compiled tree cache all give the substituted tree."""
    with substituted("corrected", _always_back):
        seen = (supervisor_tree("corrected", CFG.params), pipeline("corrected", CFG.params).tree)
        paths = compiled("corrected", CFG.params).leaf_paths
    assert seen == (Leaf(State.Backward),) * 2 and len(paths) == 1


def test_fixed_pipeline_is_accepted() -> None:
    """A Pipeline (not a function of the original) may be substituted as it is."""
    fixed = replace(pipeline("corrected", CFG.params, CFG.law, CFG.policy), tree=Leaf(State.Pause))
    with substituted("corrected", fixed):
        assert _decide() is State.Pause


def test_other_variants_are_untouched() -> None:
    """A substitution for one variant leaves the others as written."""
    with substituted("corrected", _always_back):
        tree = supervisor_tree("prose", CFG.params)
    assert tree == supervisor_tree("prose", CFG.params) and tree != Leaf(State.Backward)


def test_nested_substitution_is_an_error() -> None:
    """A second substitution of the same variant while one is in force is refused."""
    with substituted("corrected", _always_back), pytest.raises(InputError), substituted("corrected", _always_back):
        pass
