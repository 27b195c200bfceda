"""Symbolic (sympy) obligations: the paper's equations 3-16 and each configuration's checks.

Three groups, so that nothing is duplicated when several configurations are selected:

- paper audits (``EQ-3`` ... ``EQ-16-ARC``; variant None, role audit), once;
- implementation agreement (``IMPL-EQ-n``, ``IMPL-ARC``; variant None, role requirement, since
  they hold navproof's own code to the equations), once, at every distinct selected parameter set;
- per configuration (variant = its name, role = its selected role): ``GEOM-FOOTPRINT``,
  ``STEP-CLEARANCE`` and the obligations of the velocity law it runs, ``EQ-16-*`` for the paper's
  law or ``ARC-*`` for navproof's arc law, at its parameters, and ``SENSE-BLIND-RAY``/``-CONE``
  (what each beam model cannot see at its sensor table).
"""

from __future__ import annotations

from collections.abc import Sequence

from proofs.obligation import Obligation
from proofs.symbolic import agreement, arc_law, blind, clearance, eq16_law, motion, partition, sensing
from spec.configs import Selected


def obligations(selected: Sequence[Selected]) -> list[Obligation]:
    """The symbolic obligations for the selected configurations."""
    out = [*sensing.audits(), *partition.audits(), *motion.audits(), *eq16_law.audits()]
    for sel in selected:
        # A plugin's velocity law has no derivation here to check: its commands are proved like any law's (CMD-*).
        laws = {"eq16": eq16_law.requirements, "arc": arc_law.requirements}
        law = laws[sel.config.law](sel) if sel.config.law in laws else []
        out += [*law, *clearance.requirements(sel), *blind.requirements(sel)]
    out += agreement.requirements({s.config.name: s.config.params for s in selected})
    return out
