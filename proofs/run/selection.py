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


def select_controller(controller_file: str, params_file: str | None) -> list[Selected]:
    """A user's controller file as the one configuration of a run, held to its requirements, at
    ``params_file`` over navproof's own parameters (a sensor array the file's regions cannot use
    fails here, before any work)."""
    from navproof.plugins import when_missing
    from spec.configs import REQUIREMENT, Config
    from spec.params import CORRECTED
    from spec.supervisor import register, variant_tree
    from spec.treefile import load_controller

    ctl = when_missing(lambda: load_controller(controller_file))  # it may name a plugin's law or policy
    params = CORRECTED if params_file is None else load_params(params_file, CORRECTED)
    variant_tree(register(ctl), params)
    return [Selected(Config(ctl.name, ctl.name, ctl.law, ctl.policy, params, ours=True), REQUIREMENT)]
