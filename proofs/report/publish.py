"""Atomic publication of a report: a run that fails or is killed leaves the previous report whole.

A check writes everything (counterexample scenarios during the run, then the four report files)
into a staging folder inside the output folder, on the same file system. Only when all of it is
written are the entries moved into place, each with an atomic rename, report.html last; until
then the previous report is untouched, and a killed run leaves only a hidden staging folder that
the next run removes. Other files in the output folder (such as reports/README.md) are never
touched.
"""

from __future__ import annotations

import dataclasses
import os
import shutil
import tempfile
from pathlib import Path

from proofs.records import FuzzDetails
from proofs.results import Result
from spec.errors import InputError

_PREFIX = ".navproof-staging-"

#: Entries a report consists of, in the order they are published (the page a person opens last).
ENTRIES = ("scenarios", "results.json", "junit.xml", "report.md", "report.html")


class Staging:
    """A staging folder for one report; ``publish`` moves it into place, ``discard`` drops it."""

    def __init__(self, out_dir: str | Path) -> None:
        self.out_dir = Path(out_dir)
        try:
            self.out_dir.mkdir(parents=True, exist_ok=True)
            _remove_abandoned(self.out_dir)
            self.path = Path(tempfile.mkdtemp(prefix=f"{_PREFIX}{os.getpid()}-", dir=self.out_dir))
        except OSError as exc:
            raise InputError(f"out={str(self.out_dir)!r}: cannot write ({exc.strerror or exc})") from None
        (self.path / "scenarios").mkdir()

    def relocate(self, result: Result) -> Result:
        """The result with every mention of a staged path pointing where publication puts it."""
        staged, final = str(self.path), str(self.out_dir)
        details = result.details
        if isinstance(details, FuzzDetails):  # the only record that names a saved file by path
            details = dataclasses.replace(details, scenario_file=details.scenario_file.replace(staged, final))
        return dataclasses.replace(result, message=result.message.replace(staged, final), details=details)

    def publish(self) -> list[Path]:
        """Move every staged entry into the output folder; returns the published paths."""
        old = self.path / ".previous"
        old.mkdir()
        published = []
        for name in ENTRIES:
            src, dst = self.path / name, self.out_dir / name
            if not src.exists():
                continue
            if src.is_dir():
                if dst.exists():
                    # A folder cannot be replaced by rename while it exists: move the old one aside.
                    os.replace(dst, old / name)
                if any(src.iterdir()):
                    os.replace(src, dst)
                    published.append(dst)
                continue
            os.replace(src, dst)
            published.append(dst)
        self.discard()
        return published

    def discard(self) -> None:
        """Remove the staging folder and anything left in it."""
        shutil.rmtree(self.path, ignore_errors=True)


def _remove_abandoned(out_dir: Path) -> None:
    """Delete staging folders of runs that were killed (their process no longer exists)."""
    for p in out_dir.glob(f"{_PREFIX}*"):
        try:
            pid = int(p.name[len(_PREFIX) :].split("-")[0])
        except ValueError:
            continue
        if pid != os.getpid() and not _alive(pid):
            shutil.rmtree(p, ignore_errors=True)


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True
