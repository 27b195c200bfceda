"""Output paths checked before any work starts, so a bad ``--json``/``--junit``/``--plot``/``--save``/
``--out`` is a one-line error at once instead of a traceback, or a failure after the whole run.

A FILE must not be a folder, and its parent must be an existing, writable folder. A DIR may not
exist yet (it is created when written), but then its nearest existing ancestor must be a writable
folder; an existing DIR must be a writable folder.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from pathlib import Path

from spec.errors import InputError


def output_file(path: str, name: str) -> None:
    """Raise InputError unless ``path`` can be written as a file (``name`` is the argument)."""
    _guarded(_check_file, path, name)


def output_dir(path: str, name: str) -> None:
    """Raise InputError unless ``path`` is, or can be created as, a writable folder."""
    _guarded(_check_dir, path, name)


def _guarded(check: Callable[[str, str], None], path: str, name: str) -> None:
    # A NUL byte or an over-long name makes the file system calls raise, not answer.
    if not path or "\0" in path:
        raise InputError(f"{name}={path!r}: expected a path")
    try:
        check(path, name)
    except OSError as exc:
        raise InputError(f"{name}={path!r}: {exc.strerror or exc}") from None


def _check_file(path: str, name: str) -> None:
    p = Path(path)
    if p.is_dir():
        raise InputError(f"{name}={path!r}: is a folder, expected a file")
    parent = p.parent
    if not parent.exists():
        raise InputError(f"{name}={path!r}: folder {str(parent)!r} does not exist")
    if not parent.is_dir():
        raise InputError(f"{name}={path!r}: {str(parent)!r} is not a folder")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise InputError(f"{name}={path!r}: folder {str(parent)!r} is not writable")
    if p.exists() and not os.access(p, os.W_OK):
        raise InputError(f"{name}={path!r}: file is not writable")


def _check_dir(path: str, name: str) -> None:
    p = Path(path)
    if p.exists():
        if not p.is_dir():
            raise InputError(f"{name}={path!r}: is a file, expected a folder")
        if not os.access(p, os.W_OK | os.X_OK):
            raise InputError(f"{name}={path!r}: folder is not writable")
        return
    ancestor = p.absolute().parent
    while not ancestor.exists():
        ancestor = ancestor.parent
    if not ancestor.is_dir():
        raise InputError(f"{name}={path!r}: {str(ancestor)!r} is not a folder")
    if not os.access(ancestor, os.W_OK | os.X_OK):
        raise InputError(f"{name}={path!r}: cannot create it, {str(ancestor)!r} is not writable")
