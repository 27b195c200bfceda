"""Simulator mutants: each edits the code the campaigns run, and the harness's own check kills it."""

from __future__ import annotations

from pathlib import Path

import pytest

from nav_impl.fast import kernels
from nav_impl.sim import episode
from proofs.fuzz.harness import harness_obligations
from proofs.mutation.sim import SIM_MUTANTS, SimMutant, StaleMutantError
from proofs.results import Verdict
from spec.configs import select

BY_OPERATOR = {m.operator: m for m in SIM_MUTANTS}
HARNESS = {ob.id: ob for ob in harness_obligations(select("corrected"))}


def test_every_kernel_edit_matches_the_compiled_loop() -> None:
    """Each simulator mutant's text edit applies to the kernels the compiled loop compiles, and changes them."""
    text = Path(kernels.__file__).read_text(encoding="utf-8")
    assert all(m.kernels(text) != text for m in SIM_MUTANTS)


def test_a_stale_edit_is_an_error() -> None:
    """An edit that no longer matches the kernels raises instead of making a mutant that changes nothing."""
    with pytest.raises(StaleMutantError):
        SimMutant("x", "x", (), (("no such kernel text", ""),)).kernels("def arc(): pass\n")


def test_applied_restores_the_reference() -> None:
    """Leaving a mutant's block rebinds the reference simulator's own functions."""
    before = episode.first_contact
    with BY_OPERATOR["collision-sweep"].applied():
        assert episode.first_contact is not before
    assert episode.first_contact is before


@pytest.mark.slow
@pytest.mark.parametrize(
    ("operator", "check"),
    [
        ("kinematics", "HARNESS-KINEMATICS"),
        ("collision-sweep", "HARNESS-SWEPT-CONTACT"),
        ("sonar-origin", "HARNESS-SONAR-ORIGIN"),
    ],
)
def test_the_harness_check_kills_its_mutant(operator: str, check: str) -> None:
    """Each simulator slip, compiled into the loop the campaigns run, makes its harness self-check refute."""
    with BY_OPERATOR[operator].applied():
        assert HARNESS[check].check(120.0).verdict is Verdict.refuted
