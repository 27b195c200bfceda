"""The compiled loop's disk cache: modules of other kernels are pruned once unused, the rest kept."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from nav_impl.controller import Controller
from nav_impl.fast import jit
from spec.configs import CONFIGS

NOW = 1_000_000.0
OLD = NOW - jit.STALE_AFTER_S - 1.0
CURRENT = "# navproof loop kernels current"


def _module(d: Path, name: str, first_line: str, used_at: float) -> list[Path]:
    """A module file, its use mark and its numba and bytecode files, all last touched at ``used_at``."""
    (d / "__pycache__").mkdir(exist_ok=True)
    files = [
        d / f"navproof_loop_{name}.py",
        d / f"navproof_loop_{name}.used",
        d / "__pycache__" / f"navproof_loop_{name}.episode-700.py311.nbi",
        d / "__pycache__" / f"navproof_loop_{name}.episode-700.py311.1.nbc",
        d / "__pycache__" / f"navproof_loop_{name}.cpython-311.pyc",
    ]
    for f in files:
        f.write_text(f"{first_line}\nbody\n")
        os.utime(f, (used_at, used_at))
    return files


def test_a_module_of_other_kernels_unused_past_the_grace_period_is_deleted_with_its_files(tmp_path: Path) -> None:
    """Every file of a stale module goes; the names pruned are returned."""
    files = _module(tmp_path, "a", "# navproof loop kernels other", OLD)
    assert jit.prune(tmp_path, CURRENT, now=NOW) == ["navproof_loop_a"]
    assert not any(f.exists() for f in files)


def test_modules_of_the_current_kernels_recently_used_or_kept_stay(tmp_path: Path) -> None:
    """Current kernels, a use within the grace period and the caller's own module are never pruned."""
    kept = [
        *_module(tmp_path, "current", CURRENT, OLD),
        *_module(tmp_path, "recent", "# navproof loop kernels other", NOW - 60.0),
        *_module(tmp_path, "mine", "# navproof loop kernels other", OLD),
    ]
    assert jit.prune(tmp_path, CURRENT, keep="navproof_loop_mine", now=NOW) == []
    assert all(f.exists() for f in kept)


def test_a_recent_use_mark_keeps_an_old_module_file(tmp_path: Path) -> None:
    """The ``.used`` mark, not the module's own mtime (numba's source stamp), says when it was used."""
    files = _module(tmp_path, "b", "# navproof loop kernels other", OLD)
    os.utime(files[1], (NOW, NOW))
    assert jit.prune(tmp_path, CURRENT, now=NOW) == []


def test_a_module_without_a_use_mark_has_the_long_grace_period(tmp_path: Path) -> None:
    """A module of a checkout that marks no use is kept for UNMARKED_AFTER_S after it was written."""
    files = _module(tmp_path, "d", "# navproof loop kernels other", OLD)
    files[1].unlink()
    assert jit.prune(tmp_path, CURRENT, now=NOW) == []
    assert jit.prune(tmp_path, CURRENT, now=OLD + jit.UNMARKED_AFTER_S + 1.0) == ["navproof_loop_d"]


def test_another_process_s_temporary_files_are_left_alone(tmp_path: Path) -> None:
    """A numba cache file being written (``*.tmp.<uid>``) by another process is not deleted."""
    _module(tmp_path, "c", "# navproof loop kernels other", OLD)
    tmp = tmp_path / "__pycache__" / "navproof_loop_c.episode-700.py311.nbi.tmp.0123456789abcdef"
    tmp.write_text("partial")
    jit.prune(tmp_path, CURRENT, now=NOW)
    assert tmp.exists()


@pytest.mark.skipif(not jit.AVAILABLE, reason="numba is not installed")
def test_a_module_is_stamped_with_the_kernels_it_was_made_from() -> None:
    """The compiled module's first line is the stamp of the kernels on disk, so prune keeps it."""
    cfg = CONFIGS["corrected"]
    mod = jit.module(Controller(cfg.variant, cfg.params, cfg.law, cfg.policy).program)
    assert Path(str(mod.__file__)).read_text().partition("\n")[0] == jit.current_stamp()
