"""Configurations: a supervisor variant with its velocity law, direction policy and parameters.

An obligation belongs to a configuration. The paper's configurations (``printed``, ``prose``)
run Eq. 16 with the ``paper`` direction policy (turns as pure rotations, the reading under which
Eq. 16 keeps phi_d in [-pi/2, pi/2]) at the paper's published values except v_max, which the
paper's text lost: they run at navproof's own v_max = 0.3 m/s, not the paper's (the Section 4
reproduction runs them at both readings of the lost value too, spec.paper.V_MAX_READINGS).
navproof's own (``corrected``) runs the arc law with the ``sector`` policy at parameters chosen
so that its requirements hold. ``corrected-dsred`` audits the paper's run-time D_s reduction for
a narrow passage (spec.dsred) at navproof's reading of it, D_s = 0.1 m away from passages and
D_s_min = 0.01 m in one, at the paper's R = 0.22 m: the paper's trees stop before the doorway
(printed flip-flops, prose has no rule on its Option-2 tie), so navproof's tree carries the
mechanism to the passage. Every property is held at D_s_min.

``corrected-stateful`` is navproof's stateful variant (spec/trees/corrected-stateful.toml: a
latched turn side that decides only when neither side is more open, hysteresis on Option 1,
sonars 0 and 7 checked against oP1) at corrected's parameters: a requirement beside corrected,
held to corrected's catalogue (it proves every obligation corrected proves) and to the bounded
checks of its memory (BMC-*). ``corrected-stateful-dsred`` is navproof's design for the Section 4
worlds: that stateful tree with the run-time D_s reduction of corrected-dsred at the paper's R =
0.22 m (the doorways are 0.46-0.62 m, so R + D_s = 0.4 m cannot pass them). It is audited, not
required: held at D_s_min, it keeps corrected-dsred's refutations.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

from spec.errors import InputError
from spec.params import CORRECTED, PAPER, PAPER_DSRED, Params

REQUIREMENT = "requirement"
AUDIT = "audit"


@dataclass(frozen=True)
class Config:
    """One configuration under verification."""

    name: str
    variant: str
    law: str
    policy: str
    params: Params
    ours: bool  # navproof's own (a requirement) vs audited beside ours

    def with_params(self, params: Params) -> Config:
        """The same configuration at other parameters."""
        return replace(self, params=params)


CONFIGS: dict[str, Config] = {
    "printed": Config("printed", "printed", "eq16", "paper", PAPER, ours=False),
    "prose": Config("prose", "prose", "eq16", "paper", PAPER, ours=False),
    "corrected": Config("corrected", "corrected", "arc", "sector", CORRECTED, ours=True),
    "corrected-stateful": Config("corrected-stateful", "corrected-stateful", "arc", "sector", CORRECTED, ours=True),
    "corrected-dsred": Config("corrected-dsred", "corrected", "arc", "sector", PAPER_DSRED, ours=False),
    "corrected-stateful-dsred": Config(
        "corrected-stateful-dsred", "corrected-stateful", "arc", "sector", PAPER_DSRED, ours=False
    ),
}

SELECTIONS = (*CONFIGS, "all")


def configs() -> dict[str, Config]:
    """Every configuration by name: the built-in ones, then each registered user controller
    (spec.supervisor.register) at navproof's own parameters with its file's law and policy."""
    from spec.supervisor import user_controllers

    user = {c.name: Config(c.name, c.name, c.law, c.policy, CORRECTED, ours=True) for c in user_controllers()}
    return {**CONFIGS, **user}


@dataclass(frozen=True)
class Selected:
    """A configuration as selected on the command line, with the role its obligations take."""

    config: Config
    role: str


def select(selection: str, params: Params | None = None) -> list[Selected]:
    """The configurations a ``--variant`` selection names, with roles.

    Selected alone, a configuration is held to its requirements; with ``all``, the paper's
    configurations are audits beside navproof's own requirements.
    """
    if selection not in SELECTIONS:
        raise InputError(f"variant={selection!r}: expected one of {', '.join(SELECTIONS)}")
    names = list(CONFIGS) if selection == "all" else [selection]
    out = []
    for name in names:
        cfg = CONFIGS[name] if params is None else CONFIGS[name].with_params(params)
        role = REQUIREMENT if (selection != "all" or cfg.ours) else AUDIT
        out.append(Selected(cfg, role))
    return out
