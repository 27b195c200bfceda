"""The report's figures, drawn with proofs.render.svg.

Episode plots are the simulator's own Fig. 7-like figure (proofs.fuzz.figure) of a replay: a
counterexample's saved scenario file, or the paper's scenario under the configuration that ran.
A replay is plotted only when its digest equals the one the result recorded, so the figure shows
exactly the episode the verdict is about.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from nav_impl.sim.scenario import load_scenario
from proofs.fuzz.figure import episode_figure
from proofs.fuzz.paper import best_scenario
from proofs.records import FuzzWitness, SimDetails
from proofs.render.svg import Axes, figure
from proofs.report.badge import config_name
from proofs.report.document import Figure, Note
from proofs.report.falsification import scenario_of, sonar_of
from proofs.results import KINDS, Result, Verdict

#: Verdict colours, matching the badges of the HTML page.
VERDICT_COLOURS = {
    Verdict.proved: "#1a7f37",
    Verdict.not_refuted: "#0969da",
    Verdict.refuted: "#cf222e",
    Verdict.unknown: "#9a6700",
    Verdict.error: "#8250df",
    Verdict.killed: "#1a7f37",
    Verdict.survived: "#cf222e",
    Verdict.equivalent: "#0969da",
}


def counts_chart(results: Sequence[Result]) -> Figure | None:
    """Stacked bars: obligations per kind, split by verdict."""
    kinds = [k for k in KINDS if any(r.kind == k for r in results)]
    if not kinds:
        return None
    ax = Axes(
        title="obligations per kind and verdict",
        ylabel="obligations",
        width_px=560,
        height_px=280,
        xlim=(-0.6, len(kinds) - 0.4),
        xticks=[(i, k) for i, k in enumerate(kinds)],
    )
    seen: set[Verdict] = set()
    top = max(sum(r.kind == k for r in results) for k in kinds)
    for i, k in enumerate(kinds):
        base = 0
        for v in Verdict:
            n = sum(r.kind == k and r.verdict is v for r in results)
            if not n:
                continue
            ax.polygon(
                [(i - 0.3, base), (i + 0.3, base), (i + 0.3, base + n), (i - 0.3, base + n)],
                fill=VERDICT_COLOURS[v],
                stroke="#ffffff",
                label="" if v in seen else v.value,
            )
            seen.add(v)
            base += n
        ax.text(i - 0.1, base + 0.03 * top, str(base), size_px=12)
    ax.ylim = (0, top * 1.2 + 0.5)
    svg = figure([ax], ids="counts-")
    return Figure(
        svg.strip(), "Obligations of this run per kind, coloured by verdict (the table above has the numbers).", "fig-counts"
    )


def _episode_figure(scenario: Any, expected_digest: str | None, title: str) -> tuple[str | None, str]:
    """(svg, note): the replayed episode's figure, or None and why not."""
    episode = scenario.run()
    if expected_digest and episode.digest() != expected_digest:
        return None, "its replay does not reproduce the recorded episode (digest differs), so it is not plotted"
    return episode_figure(scenario, episode, title=title), "replayed bit for bit (digest matches the result)"


def trajectory_figure(r: Result, scenarios: Path | None) -> Figure | Note | None:
    """A counterexample's path, from its saved scenario file replayed."""
    name = scenario_of(r)
    if scenarios is None or name is None or not (scenarios / name).is_file():
        return None
    sc = load_scenario(scenarios / name)
    digest = sc.expected.digest if sc.expected is not None else None
    outcome = r.witness.outcome if isinstance(r.witness, FuzzWitness) else ""
    svg, why = _episode_figure(sc, digest, f"{r.id} ({config_name(r)}): {outcome}")
    if svg is None:
        return Note((f"Scenario {name}: {why}.",), "warn")
    caption = (
        f"(a) path with sonar points, start, goal and final footprint; (b) heading; (c) v and omega. Scenario {name}, {why}."
    )
    return Figure(_unique_ids(svg, _tag(r)).strip(), caption, "fig-" + _tag(r).rstrip("-"))


def experiment_figures(sims: Sequence[Result], configs: Mapping[str, Any]) -> list[Figure | Note]:
    """Fig. 7-like plots of each simulated paper experiment: path with sonar points, heading, v and omega."""
    out: list[Figure | Note] = []
    for r in sims:
        cfg = configs.get(config_name(r))
        if cfg is None or r.id != "SIM-PAPER-EXPERIMENT":
            continue
        if not isinstance(r.details, SimDetails):
            continue
        sc = best_scenario(cfg, r.details)
        svg, why = _episode_figure(sc, r.details.digest, f"{config_name(r)}: {r.details.outcome} at t = {r.details.time_s:.1f} s")
        if svg is None:
            out.append(Note((f"{config_name(r)}, paper scenario: {why}.",), "warn"))
        else:
            out.append(
                Figure(
                    _unique_ids(svg, _tag(r)).strip(),
                    f"{config_name(r)}: (a) the path executed with sonar points (Fig. 7a), (b) heading "
                    f"(Fig. 7b), (c) linear and angular velocities (Fig. 7c); {why}.",
                    "fig-" + _tag(r).rstrip("-"),
                )
            )
    return out


def _tag(r: Result) -> str:
    """A prefix for one result's figure ids, stable from run to run."""
    raw = f"{r.id}-{config_name(r)}-{sonar_of(r) or ''}".lower()
    return "".join(c if c.isalnum() else "-" for c in raw) + "-"


def _unique_ids(svg: str, tag: str) -> str:
    """Prefix the figure's clip-path ids so that several figures can share one HTML page."""
    return svg.replace('id="p', f'id="{tag}p').replace("url(#p", f"url(#{tag}p")
