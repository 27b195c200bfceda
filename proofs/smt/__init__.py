"""SMT (z3) obligations: the supervisor's and the command-level property catalogues over all
inputs, per configuration.

Each catalogue property (``spec.properties``) that applies to a configuration's variant becomes
one obligation about that configuration's guarded rule tree at its parameters; the check
compiles the tree and the claim to z3 (``proofs.smt.reals``, ``proofs.smt.doubles``) and
replays every witness on the compiled controller (``proofs.smt.replay``). Each command-level
property (``spec.commands``) becomes one obligation about the configuration's whole pipeline
(``proofs.smt.command``), replayed on its compiled scalar and numpy forms.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from functools import partial

from proofs.obligation import Obligation, Outcome
from proofs.smt.command import command_properties, decide_command
from proofs.smt.prove import decide
from spec.commands import CommandProperty
from spec.configs import Config, Selected
from spec.pipeline import pipeline
from spec.properties import Property, properties_for
from spec.supervisor import supervisor_tree


def _check(prop: Property, config: Config, budget_s: float) -> Outcome:
    # The details say whether the property only restates a rule (deliverable 5 of issue 10).
    return decide(prop, supervisor_tree(config.variant, config.params), config.params, budget_s)


#: Seconds a command-level property may take for an audited configuration (a requirement's may
#: take ``proofs.smt.command.PROPERTY_S``): the paper's laws mostly end unknown, and fast.
AUDIT_S = 15.0


def _check_command(prop: CommandProperty, config: Config, role: str, budget_s: float) -> Outcome:
    pipe = pipeline(config.variant, config.params, config.law, config.policy)
    return decide_command(prop, pipe, config.params, budget_s if role == "requirement" else min(budget_s, AUDIT_S))


def _equivalence(form: str, config: Config, budget_s: float) -> Outcome:
    from nav_impl.controller import compiled_pipeline
    from proofs.smt.equivalence import validate
    from spec.pipeline import pipeline

    c = config
    cp = compiled_pipeline(c.variant, c.params, c.law, c.policy)
    return validate(form, cp, pipeline(c.variant, c.params, c.law, c.policy), c.params, budget_s)


def _smt(id_: str, statement: str, sel: Selected, check: Callable[[float], Outcome]) -> Obligation:
    return Obligation(id=id_, kind="smt", statement=statement, role=sel.role, variant=sel.config.name, check=check, stage="smt")


def obligations(selected: Sequence[Selected]) -> list[Obligation]:
    """One obligation per applicable catalogue property (supervisor, then command-level) and
    selected configuration, and the translation validation of each generated form
    (IMPL-CONTROLLER-EQUIV-*)."""
    equiv = (
        "the generated {form} controller computes the z3 model's (state, v, omega) bit for bit "
        "(NaN equal to NaN) and never raises, for every double reading, rho and xi"
    )
    return (
        [
            _smt(p.id, p.statement, sel, partial(_check, p, sel.config))
            for sel in selected
            for p in properties_for(sel.config.variant)
        ]
        + [
            _smt(p.id, p.statement, sel, partial(_check_command, p, sel.config, sel.role))
            for sel in selected
            for p in command_properties(sel.config)
        ]
        + [
            _smt(f"IMPL-CONTROLLER-EQUIV-{form.upper()}", equiv.format(form=form), sel, partial(_equivalence, form, sel.config))
            for sel in selected
            for form in ("scalar", "numpy")
        ]
    )
