"""Mutation of a user's controller file (``navproof mutate --controller FILE``), as for the built-in trees."""

from __future__ import annotations

from pathlib import Path

import pytest

from proofs.cli import main
from proofs.mutation import mutants
from proofs.mutation.kill import baseline, judge
from proofs.mutation.mutant import pipeline_mutants
from proofs.results import Verdict
from proofs.run.catalogue import proof_obligations
from proofs.run.selection import select_controller
from spec.configs import Selected
from spec.pipeline import pipeline
from tests.proofs.test_cli_controller import TREE

BUDGET_S = 60.0


@pytest.fixture(scope="module")
def selected(tmp_path_factory: pytest.TempPathFactory) -> Selected:
    """The user's controller file, loaded as the one configuration of a run."""
    path = tmp_path_factory.mktemp("ctl") / "tree.toml"
    path.write_text(TREE, encoding="utf-8")
    return select_controller(str(path), None)[0]


def test_a_controller_file_gets_a_mutant_for_every_slip_of_its_tree(selected: Selected) -> None:
    """The tree layer of a user's controller has one mutant per slip of its own guarded tree."""
    cfg = selected.config
    original = pipeline(cfg.variant, cfg.params, cfg.law, cfg.policy)
    found = pipeline_mutants(cfg.variant, original, cfg.params, cfg.law, cfg.policy, ("tree",))
    assert len(found) == len(list(mutants(original.tree, cfg.params))) > 0


def test_removing_the_zone_rule_of_a_controller_file_is_killed(selected: Selected) -> None:
    """Deleting the user's Pause rule (else kept) is killed by an honest property: Pause is no longer reachable."""
    cfg = selected.config
    original = pipeline(cfg.variant, cfg.params, cfg.law, cfg.policy)
    m = next(
        m
        for m in pipeline_mutants(cfg.variant, original, cfg.params, cfg.law, cfg.policy, ("tree",))
        if m.path == "E" and m.description.endswith("removed, else kept")
    )
    oracles = [ob for ob in proof_obligations([selected]) if ob.id == "SUP-REACH-PAUSE"]
    base = baseline(oracles, cfg.variant, lambda _: BUDGET_S, jobs=1)
    out = judge(m, original, base, oracles, lambda _: BUDGET_S, BUDGET_S, False, BUDGET_S)
    assert out.verdict is Verdict.killed, out.message


def test_mutate_refuses_a_variant_and_a_controller_together(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """``--variant`` and ``--controller`` together are a usage error (exit 2)."""
    (tmp_path / "tree.toml").write_text(TREE, encoding="utf-8")
    assert main(["mutate", "--variant", "prose", "--controller", str(tmp_path / "tree.toml")]) == 2
    assert "not allowed with argument" in capsys.readouterr().err


def test_mutate_names_a_missing_controller_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """A controller file that does not exist is one usage line, exit 2, before any work."""
    assert main(["mutate", "--controller", str(tmp_path / "missing.toml")]) == 2
    err = capsys.readouterr().err
    assert "missing.toml" in err and err.count("\n") == 1
