"""The configurations a run covers: a ``--variant`` selection, each with a ``--params`` file over
its own parameters."""

from __future__ import annotations

from spec.configs import Selected, select
from spec.params import load_params


def select_configs(variant: str, params_file: str | None) -> list[Selected]:
    """The configurations ``variant`` names (with their roles), ``params_file`` applied to each."""
    sel = select(variant)
    if params_file is None:
        return sel
    return [Selected(s.config.with_params(load_params(params_file, s.config.params)), s.role) for s in sel]
