"""SMT obligations of a user's properties file (spec.propfile): one per property and configuration.

Each property is built against the configuration's own controller file (its quantities and
conditions) on its sensor array and decided by ``proofs.smt.prove.decide`` like a catalogue
property, so its witnesses are replayed on the compiled controller and its verdicts mean the same.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace
from functools import partial

from proofs.obligation import Obligation, Outcome
from proofs.records import SmtDetails
from proofs.smt.prove import decide
from spec.configs import Config, Selected
from spec.propfile import PropertyFile
from spec.supervisor import controller, supervisor_tree


def _check(pf: PropertyFile, pid: str, config: Config, budget_s: float) -> Outcome:
    (prop,) = [p for p in pf.catalogue(controller(config.variant), config.params) if p.id == pid]
    out = decide(prop, supervisor_tree(config.variant, config.params), config.params, budget_s)
    details = out.details if out.details is not None else SmtDetails()
    assert isinstance(details, SmtDetails)
    return replace(out, details=replace(details, claim=prop.label.claim, claim_reason=prop.label.reason))


def obligations(selected: Sequence[Selected], pf: PropertyFile) -> list[Obligation]:
    """One SMT obligation per property of ``pf`` and selected configuration, with that configuration's role."""
    for sel in selected:
        pf.catalogue(controller(sel.config.variant), sel.config.params)  # a name the array cannot build fails here
    return [
        Obligation(
            id=p.id,
            kind="smt",
            statement=f"{p.statement} (user property, {pf.origin})",
            role=sel.role,
            variant=sel.config.name,
            check=partial(_check, pf, p.id, sel.config),
            stage="smt",
        )
        for sel in selected
        for p in pf.properties
    ]
