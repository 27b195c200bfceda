"""Every obligation navproof knows, for a selection of configurations, from every backend."""

from __future__ import annotations

from collections.abc import Sequence

from proofs.obligation import Obligation
from proofs.run.runner import report_progress
from spec.configs import Selected


def proof_obligations(selected: Sequence[Selected]) -> list[Obligation]:
    """Symbolic (sympy) and SMT (z3) obligations: what ``navproof prove`` runs."""
    from proofs.smt import obligations as smt_obligations
    from proofs.smt.bmc import obligations as bmc_obligations
    from proofs.symbolic import obligations as symbolic_obligations

    return [*symbolic_obligations(selected), *smt_obligations(selected), *bmc_obligations(selected)]


def search_obligations(
    selected: Sequence[Selected],
    *,
    examples: int,
    seed: int,
    sensors: Sequence[str],
    save_dir: str | None,
    seeds: int = 1,
    paper_worlds: int | None = None,
) -> list[Obligation]:
    """Falsification campaigns (hypothesis) per sonar model, each at ``seeds`` seeds from ``seed``,
    the paper's experiment with the first of ``sensors`` over ``paper_worlds`` worlds (None: its
    fast default), and the harness's self-checks: what ``navproof fuzz`` runs. Campaigns report
    their examples to the runner."""
    from proofs.fuzz import obligations, paper_obligations
    from proofs.fuzz.harness import harness_obligations

    campaigns = obligations(
        selected, examples=examples, seed=seed, seeds=seeds, sensors=sensors, save_dir=save_dir, progress=report_progress
    )
    return [*campaigns, *paper_obligations(selected, sensor=sensors[0], worlds=paper_worlds), *harness_obligations(selected)]


def montecarlo_obligations(
    selected: Sequence[Selected], *, episodes: int, seed: int, sensors: Sequence[str], save_dir: str | None
) -> list[Obligation]:
    """Monte-Carlo campaigns (kind ``campaign``) of the requirement configurations, one per sonar
    model: collision rates with confidence intervals beside the searches (none when ``episodes`` is 0)."""
    from proofs.fuzz.montecarlo import obligations

    if episodes < 1:
        return []
    required = [s for s in selected if s.role == "requirement"]
    return obligations(required, episodes=episodes, seed=seed, sensors=sensors, save_dir=save_dir, progress=report_progress)


def catalogue_kinds() -> dict[str, str]:
    """Obligation id -> kind over every configuration and sonar model: what an acceptance may name."""
    from nav_impl.sim.sonar import SONAR_MODELS
    from spec.configs import select

    sel = select("all")
    obs = [
        *proof_obligations(sel),
        *search_obligations(sel, examples=1, seed=0, sensors=SONAR_MODELS, save_dir=None),
        *montecarlo_obligations(sel, episodes=1, seed=0, sensors=SONAR_MODELS, save_dir=None),
    ]
    return {ob.id: ob.kind for ob in obs}
