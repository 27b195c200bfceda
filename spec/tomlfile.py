"""Read a TOML input file, turning OS, encoding and syntax errors into one-line navproof errors."""

from __future__ import annotations

import tomllib
from pathlib import Path
from typing import Any

from spec.errors import NavproofError

#: An input TOML file's size is bounded: a parameter or accept file is a few kilobytes.
MAX_BYTES = 1024 * 1024


def read_toml(path: str | Path, name: str, error: type[NavproofError]) -> dict[str, Any]:
    """The parsed file; a missing, unreadable, oversized, non-UTF-8 or malformed file raises
    ``error`` as ``name=path``."""
    p = Path(path)
    try:
        size = p.stat().st_size
        if size > MAX_BYTES:
            raise error(f"{name}={str(p)!r}: {size} bytes, more than the {MAX_BYTES} an input file may have")
        text = p.read_bytes().decode("utf-8")
    except OSError as exc:
        raise error(f"{name}={str(p)!r}: cannot read ({exc.strerror or exc})") from None
    except UnicodeDecodeError as exc:
        raise error(f"{name}={str(p)!r}: not UTF-8 (byte {exc.start}: {exc.reason})") from None
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise error(f"{name}={str(p)!r}: not valid TOML ({exc})") from None
    except RecursionError:
        raise error(f"{name}={str(p)!r}: not valid TOML (nested too deeply)") from None
