"""SMT obligations of a user's properties file (spec.propfile): one per property and configuration.

A ``never`` or ``reach`` property is built against the configuration's own controller file (its
quantities and conditions) on its sensor array and decided by ``proofs.smt.prove.decide`` like a
catalogue property, so its witnesses are replayed on the compiled controller and its verdicts mean
the same. A ``command`` property is decided by the command-level backend
(``proofs.smt.command.decide_command``) on a monitor of the configuration's whole pipeline: each
state commands (1, 0) where the premise holds and its real command breaks the requirement, and
(0, 0) elsewhere, so "moves forward" of the monitor is exactly the violation, asked in IEEE doubles
with every state's law, policy and guard; a refutation is replayed on the real pipeline, whose
command the witness reports.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace
from functools import partial

import numpy as np

from nav_impl.compile import compile_pipeline
from proofs.obligation import Obligation, Outcome
from proofs.records import SmtWitness
from proofs.results import Verdict
from proofs.smt.command import decide_command
from proofs.smt.prove import decide
from spec.commands import CommandProperty, Forbid
from spec.configs import Config, Selected
from spec.params import Params
from spec.pipeline import Pipeline, pipeline
from spec.properties import Label
from spec.propfile import PropertyFile, UserCommand
from spec.rules import And, Const, Select
from spec.supervisor import controller, supervisor_tree


def _label(pf: PropertyFile) -> Label:
    return Label("consequence", f"written by the user in {pf.origin}; navproof does not judge whether it restates a rule")


def _check(pf: PropertyFile, pid: str, config: Config, budget_s: float) -> Outcome:
    (prop,) = [p for p in pf.catalogue(controller(config.variant), config.params) if p.id == pid]
    return decide(prop, supervisor_tree(config.variant, config.params), config.params, budget_s)


def monitor(pipe: Pipeline, user: UserCommand) -> Pipeline:
    """``pipe`` with each state's command replaced by (1, 0) where ``user`` is violated, else (0, 0)."""
    one, zero = Const(1.0), Const(0.0)
    commands = tuple(
        replace(c, v=Select(And((user.when, user.violated(c.v, c.omega))), one, zero), omega=zero) for c in pipe.commands
    )
    return replace(pipe, commands=commands)


def _check_command(pf: PropertyFile, pid: str, config: Config, budget_s: float) -> Outcome:
    (user,) = [u for u in pf.commands(controller(config.variant), config.params) if u.id == pid]
    pipe = pipeline(config.variant, config.params, config.law, config.policy)
    label = _label(pf)
    prop = CommandProperty(user.id, user.statement, user.domain, (Forbid(user.id.lower(), (), "moves-forward"),), label)
    out = decide_command(prop, monitor(pipe, user), config.params, budget_s)
    if out.verdict is Verdict.refuted:
        return _real_command(out, user, pipe, config.params)
    if out.verdict is Verdict.proved:
        return replace(out, message=f"{user.requirement} whenever the premise holds: {out.message}")
    return out


def _real_command(out: Outcome, user: UserCommand, pipe: Pipeline, params: Params) -> Outcome:
    """The monitor's refutation with the real pipeline's command on the witness (both forms)."""
    w = out.witness
    assert isinstance(w, SmtWitness) and w.inputs is not None and w.command is not None
    ranges, rho, xi = list(w.inputs.ranges_m), w.inputs.rho_m, w.command.xi_rad
    real = compile_pipeline(pipe, params)
    s = real.run(ranges, rho, xi)
    with np.errstate(all="ignore"):
        b = real.batch(np.array([ranges], dtype=float), np.array([rho]), np.array([xi]))
    cmd = replace(
        w.command,
        scalar_v_mps=float(s.v_mps),
        scalar_omega_radps=float(s.omega_radps),
        numpy_v_mps=float(b.v_mps[0]),
        numpy_omega_radps=float(b.omega_radps[0]),
    )
    msg = (
        f"{user.id}: the premise holds and the command breaks {user.requirement} (found by {cmd.found_by}), replayed on "
        f"the {' and '.join(cmd.violated_by)} form: (v, omega) = ({cmd.scalar_v_mps!r}, {cmd.scalar_omega_radps!r}) "
        f"scalar, ({cmd.numpy_v_mps!r}, {cmd.numpy_omega_radps!r}) numpy, state {cmd.scalar_state}"
    )
    return replace(out, witness=replace(w, command=cmd), message=msg)


def obligations(selected: Sequence[Selected], pf: PropertyFile) -> list[Obligation]:
    """One SMT obligation per property of ``pf`` and selected configuration, with that configuration's role."""
    for sel in selected:  # a name the array cannot build fails here
        pf.catalogue(controller(sel.config.variant), sel.config.params)
        pf.commands(controller(sel.config.variant), sel.config.params)
    return [
        Obligation(
            id=p.id,
            kind="smt",
            statement=f"{p.statement} (user property, {pf.origin})",
            role=sel.role,
            variant=sel.config.name,
            check=partial(_check_command if p.kind == "command" else _check, pf, p.id, sel.config),
            stage="smt",
        )
        for sel in selected
        for p in pf.properties
    ]
