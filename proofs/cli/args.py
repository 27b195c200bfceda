"""Argument parsers shared by several subcommands: number lists, params files, variants."""

from __future__ import annotations

import math

from spec.errors import InputError
from spec.params import Params, load_params


def float_list(text: str, name: str, count: int | None = None) -> list[float]:
    """Comma-separated floats; 'nan', 'inf' and '-inf' are accepted as numbers."""
    parts = [p.strip() for p in text.split(",")]
    values = []
    for p in parts:
        try:
            values.append(float(p))
        except ValueError:
            raise InputError(f"{name}={text!r}: {p!r} is not a number") from None
    if count is not None and len(values) != count:
        raise InputError(f"{name}={text!r}: expected {count} comma-separated numbers, got {len(values)}")
    return values


def finite_list(text: str, name: str, count: int) -> list[float]:
    """Like float_list, but every value must be finite."""
    values = float_list(text, name, count)
    if not all(math.isfinite(v) for v in values):
        raise InputError(f"{name}={text!r}: values must be finite")
    return values


def params_arg(path: str | None, base: Params) -> Params:
    """Params from ``--params FILE`` over ``base``, or ``base`` itself."""
    return base if path is None else load_params(path, base)
