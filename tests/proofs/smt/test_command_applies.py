"""Which command-level properties apply to a user's controller, and why the rest do not."""

from __future__ import annotations

from pathlib import Path

from proofs.run.record import params_document
from proofs.run.selection import select_controller
from proofs.smt.command import command_properties, not_applicable
from spec.commands import CATALOGUE
from spec.configs import Selected, select

RING = Path(__file__).resolve().parents[3] / "navproof" / "examples" / "ring360"


def _ring() -> Selected:
    return select_controller(str(RING / "tree.toml"), str(RING / "robot.toml"))[0]


def test_a_front_array_user_tree_gets_the_whole_catalogue(tmp_path: Path) -> None:
    """A user's tree on Table 1's front array gets every CMD-* property, as a built-in variant does."""
    tree = tmp_path / "tree.toml"
    tree.write_text('format = "navproof-tree"\nversion = 1\nname = "all-pause"\nrules = "Pause"\n', encoding="utf-8")
    (sel,) = select_controller(str(tree), None)
    assert [p.id for p in command_properties(sel.config)] == [p.id for p in CATALOGUE]


def test_the_ring_skips_only_the_reverse_property_and_says_why() -> None:
    """The 360-degree ring gets every property but CMD-NO-REVERSE-WHEN-CLEAR, whose reason names the rear sonars."""
    skipped = not_applicable(_ring().config)
    assert list(skipped) == ["CMD-NO-REVERSE-WHEN-CLEAR"] and "look behind the robot" in skipped["CMD-NO-REVERSE-WHEN-CLEAR"]


def test_the_results_name_what_does_not_apply() -> None:
    """The results' parameter document of the ring carries its not-applicable properties with their reasons."""
    doc = params_document([_ring()])
    assert set(doc["ring360"]["not_applicable"]) == {"CMD-NO-REVERSE-WHEN-CLEAR"}  # type: ignore[index]


def test_built_in_variants_skip_nothing() -> None:
    """Every built-in configuration gets the whole catalogue (the catalogue restricts none)."""
    assert all(not not_applicable(s.config) for s in select("all"))
