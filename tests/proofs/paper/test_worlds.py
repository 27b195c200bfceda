"""The world sampler: seeded, saved as scenario files, every world checked."""

from __future__ import annotations

from pathlib import Path

from nav_impl.sim.scenario import load_scenario
from proofs.paper.check import check_world, holds
from proofs.paper.worlds import paper_worlds, save_worlds
from spec.params import PAPER


def test_generated_worlds_satisfy_every_constraint_after_saving(tmp_path: Path) -> None:
    """Each of the first worlds at seed 3, saved and loaded back, passes every world constraint."""
    paths = save_worlds(tuple(paper_worlds(3, seed=3)), tmp_path, "0.1.0")
    failing = [p.name for p in paths if not holds(check_world(load_scenario(p), PAPER))]
    assert len(paths) == 3 and failing == []


def test_sampler_is_seeded() -> None:
    """The same seed draws the same worlds."""
    a = [w.scenario.world for w in paper_worlds(2, seed=5)]
    b = [w.scenario.world for w in paper_worlds(2, seed=5)]
    assert a == b
