"""Atomic output files: whole or absent, with the mode a user-created file gets."""

from __future__ import annotations

import os
import stat
from collections.abc import Iterator
from pathlib import Path

import pytest

from proofs.render.atomic import write_text_atomic


@pytest.fixture
def umask_022() -> Iterator[None]:
    old = os.umask(0o022)
    yield
    os.umask(old)


@pytest.fixture
def umask_077() -> Iterator[None]:
    old = os.umask(0o077)
    yield
    os.umask(old)


def test_written_file_is_world_readable_under_the_usual_umask(tmp_path: Path, umask_022: None) -> None:
    """Under umask 022 a written file has mode 0644 (mkstemp alone would leave 0600)."""
    write_text_atomic(tmp_path / "s.json", "{}\n")
    assert stat.S_IMODE((tmp_path / "s.json").stat().st_mode) == 0o644


def test_written_file_respects_a_strict_umask(tmp_path: Path, umask_077: None) -> None:
    """Under umask 077 a written file has mode 0600: the umask is honoured, not overridden."""
    write_text_atomic(tmp_path / "s.json", "{}\n")
    assert stat.S_IMODE((tmp_path / "s.json").stat().st_mode) == 0o600


def test_replacing_leaves_no_temporary_file(tmp_path: Path, umask_022: None) -> None:
    """Writing over an existing file replaces its text and leaves only that file in the folder."""
    (tmp_path / "s.json").write_text("old")
    write_text_atomic(tmp_path / "s.json", "new")
    assert [p.name for p in tmp_path.iterdir()] == ["s.json"] and (tmp_path / "s.json").read_text() == "new"
