"""Assemble the report document from a check's evidence, section by section."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

from nav_impl.sim.sonar import MODEL_DESCRIPTIONS
from proofs.report.blackbox import blackbox_section
from proofs.report.document import Document
from proofs.report.equations import equations_section
from proofs.report.evidence import Evidence
from proofs.report.experiment import experiment_section
from proofs.report.falsification import falsification_section
from proofs.report.ledger import config_params, ledger_section, not_applicable
from proofs.report.mutation import mutation_section
from proofs.report.plots import counts_chart, experiment_figures, trajectory_figure
from proofs.report.provenance import provenance_section
from proofs.report.summary import summary_section
from proofs.report.supervisor import supervisor_section
from spec.configs import CONFIGS


def build_document(ev: Evidence, scenarios: Path | None = None) -> Document:
    """Summary, assumption ledger, equations, supervisor, falsification, the paper's experiment, the run.

    ``scenarios`` is the folder holding the run's saved counterexamples (for their plots).
    """
    configs = {
        name: CONFIGS[str(doc.get("variant", name))].with_params(config_params(doc))
        for name, doc in ev.run.params.items()
        if isinstance(doc, Mapping) and name in CONFIGS
    }
    verdict = ev.judgement.overall.verdict.value
    names = ", ".join(ev.trees) or "-"
    subtitle = (
        f"{verdict} · navproof {ev.run.navproof_version} · {ev.budget.name} budget · configurations {names} · "
        f"{len(ev.run.results)} obligations · {ev.started_utc}"
    )
    # Present only when the results hold mutants, or check was given a mutate run's results.
    blackbox = blackbox_section(ev.run.results, ev.judgement, not_applicable(ev.run.params))
    mutation = mutation_section(ev.mutation or ev.run.results, ev.mutation_file if ev.mutation else None)
    return Document(
        title="navproof safety report",
        subtitle=subtitle,
        sections=(
            summary_section(ev, counts_chart(ev.run.results)),
            *((blackbox,) if blackbox is not None else ()),
            ledger_section(ev, MODEL_DESCRIPTIONS),
            equations_section(ev),
            supervisor_section(ev),
            falsification_section(ev, lambda r: trajectory_figure(r, scenarios)),
            experiment_section(ev, lambda sims: experiment_figures(sims, configs)),
            *((mutation,) if mutation is not None else ()),
            provenance_section(ev),
        ),
    )
