"""A rule tree as plain JSON (node type and fields), so trees built by two programs compare node for node."""

from __future__ import annotations

import dataclasses
import enum
import struct
from typing import Any


def node_json(x: Any) -> Any:
    """The JSON value of a rule-language node: ``{"node": type, field: value...}``; a float as its bit pattern."""
    if dataclasses.is_dataclass(x) and not isinstance(x, type):
        return {"node": type(x).__name__, **{f.name: node_json(getattr(x, f.name)) for f in dataclasses.fields(x)}}
    if isinstance(x, enum.Enum):
        return x.value
    if isinstance(x, float):
        return struct.pack("<d", x).hex()
    if isinstance(x, tuple):
        return [node_json(v) for v in x]
    assert isinstance(x, (int, str)), type(x)
    return x
