"""Every obligation navproof knows, for a selection of configurations, from every backend."""

from __future__ import annotations

from collections.abc import Sequence

from proofs.obligation import Obligation
from spec.configs import Selected


def proof_obligations(selected: Sequence[Selected]) -> list[Obligation]:
    """Symbolic (sympy) and SMT (z3) obligations: what ``navproof prove`` runs."""
    from proofs.smt import obligations as smt_obligations
    from proofs.symbolic import obligations as symbolic_obligations

    return [*symbolic_obligations(selected), *smt_obligations(selected)]
