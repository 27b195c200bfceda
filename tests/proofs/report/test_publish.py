"""Atomic publication: the previous report stays whole until a new one is complete."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from proofs.report.publish import Staging


def _old_report(out: Path) -> None:
    out.mkdir(exist_ok=True)
    for name in ("report.html", "report.md", "results.json", "junit.xml"):
        (out / name).write_text(f"old {name}")
    (out / "README.md").write_text("keep me")
    (out / "scenarios").mkdir(exist_ok=True)
    (out / "scenarios" / "old.json").write_text("{}")


def test_failed_run_leaves_previous_report(tmp_path: Path) -> None:
    """A run that raises before publishing leaves every previous file as it was and no staging folder."""
    _old_report(tmp_path)
    staging = Staging(tmp_path)
    (staging.path / "report.html").write_text("half a report")
    with pytest.raises(RuntimeError):
        try:
            raise RuntimeError("killed mid-run")
        finally:
            staging.discard()
    assert (tmp_path / "report.html").read_text() == "old report.html"
    assert (tmp_path / "scenarios" / "old.json").exists()
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]


def test_publish_replaces_every_entry_and_keeps_other_files(tmp_path: Path) -> None:
    """Publishing swaps in the new files and scenarios, drops the old scenarios and keeps README.md."""
    _old_report(tmp_path)
    staging = Staging(tmp_path)
    for name in ("report.html", "report.md", "results.json", "junit.xml"):
        (staging.path / name).write_text(f"new {name}")
    (staging.path / "scenarios" / "new.json").write_text("{}")
    staging.publish()
    assert (tmp_path / "report.md").read_text() == "new report.md"
    assert sorted(p.name for p in (tmp_path / "scenarios").iterdir()) == ["new.json"]
    assert (tmp_path / "README.md").read_text() == "keep me"
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]


def test_abandoned_staging_of_a_dead_process_is_removed(tmp_path: Path) -> None:
    """A staging folder left by a killed run (its pid gone) is cleaned up by the next run."""
    pid = os.fork()
    if pid == 0:
        os._exit(0)
    os.waitpid(pid, 0)
    stale = tmp_path / f".navproof-staging-{pid}-abc"
    stale.mkdir()
    Staging(tmp_path).discard()
    assert not stale.exists()


def test_relocate_points_results_at_the_published_folder(tmp_path: Path) -> None:
    """A result naming a staged scenario file names the published path instead."""
    from proofs.records import FuzzDetails
    from proofs.results import Verdict
    from tests.proofs.report.conftest import fuzz_details, result

    staging = Staging(tmp_path)
    staged = str(staging.path / "scenarios" / "x.json")
    r = staging.relocate(
        result(
            "SIM-NO-COLLISION-RAY",
            Verdict.refuted,
            kind="fuzz",
            message=f"saved to {staged}",
            details=fuzz_details(scenario_file=staged),
        )
    )
    staging.discard()
    final = str(tmp_path / "scenarios" / "x.json")
    assert r.message == f"saved to {final}" and isinstance(r.details, FuzzDetails) and r.details.scenario_file == final
