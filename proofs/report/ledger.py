"""The assumption ledger: every assumption the verdicts rest on, rendered from data.

Parameters come from the run's parameter document with their sources (spec.provenance); the
reading decisions and the direction policy are the docstrings of the code that embodies them;
what the sonar array cannot see is computed from the sensor geometry; the search sizes come from
the falsification results.
"""

from __future__ import annotations

import inspect
import math
from collections.abc import Mapping, Sequence
from typing import Any

import nav_impl.policy
from proofs.records import BlindGap, FuzzDetails, SymbolicDetails
from proofs.report.document import Block, Bullets, Code, Para, Section, Strong, Table, Text
from proofs.report.evidence import Evidence
from proofs.report.falsification import sonar_of
from proofs.report.numbers import value_text
from proofs.results import Result, Verdict
from spec.commands import CATALOGUE as COMMANDS
from spec.derived import eq5_constants, eq5_readings, zone_m
from spec.params import Params, params_from_dict
from spec.properties import CATALOGUE
from spec.provenance import CORRECTED_CHANGES, PARAM_SOURCES
from spec.regions import regions

_META = ("variant", "law", "policy", "role")
#: A configuration's catalogue properties that do not apply to it, with the reason (not a parameter).
NOT_APPLICABLE = "not_applicable"
_UNITS = (("_radps", "rad/s"), ("_mps", "m/s"), ("_rad", "rad"), ("_m", "m"), ("_s", "s"))


def unit(name: str) -> str:
    """The unit a parameter's name carries."""
    return next((u for suffix, u in _UNITS if name.endswith(suffix)), "")


def config_params(doc: Mapping[str, Any]) -> Params:
    """Params back from one configuration's entry in the results' parameter document."""
    return params_from_dict({k: v for k, v in doc.items() if k not in (*_META, NOT_APPLICABLE)}, Params())


def not_applicable(params: Mapping[str, Any]) -> dict[str, dict[str, str]]:
    """Per configuration of the results' parameter document: property id -> why it does not apply."""
    return {n: dict(doc.get(NOT_APPLICABLE, {})) for n, doc in params.items() if isinstance(doc, Mapping)}


def paragraphs(doc: str | None) -> list[str]:
    """A docstring's paragraphs after its summary line, each joined into one line."""
    text = inspect.cleandoc(doc or "")
    out: list[str] = []
    for block in text.split("\n\n")[1:]:
        # A "- " list inside a paragraph keeps one entry per item.
        items: list[list[str]] = []
        for line in block.splitlines():
            if line.startswith("- ") or not items:
                items.append([line.removeprefix("- ")])
            else:
                items[-1].append(line)
        out.extend(" ".join(" ".join(i).split()) for i in items)
    return [p for p in out if p]


def rst(text: str) -> Text:
    """Docstring text as inlines: reST ``literal`` spans become code."""
    parts = text.split("``")
    return tuple(Code(p) if i % 2 else p for i, p in enumerate(parts) if p)


def _fmt(v: object) -> str:
    return value_text(v)


def _params_table(configs: Mapping[str, Mapping[str, Any]]) -> Table:
    names = list(configs)
    first = configs[names[0]]
    fields = [k for k in first if k not in (*_META, NOT_APPLICABLE, "sensors")]
    rows: list[tuple[Text, ...]] = []
    for f in fields:
        values = [configs[n].get(f) for n in names]
        src = PARAM_SOURCES.get(f)
        where: Text = (f"{src.kind}: {src.where}",) if src else ("no source recorded",)
        changed = CORRECTED_CHANGES.get(f)
        if changed and len({_fmt(v) for v in values}) > 1:
            where = (*where, " · navproof: " + changed)
        rows.append(((Code(f),), (unit(f),), *((_fmt(v),) for v in values), where))
    meta_rows: list[tuple[Text, ...]] = [
        ((Strong(m),), ("",), *((str(configs[n].get(m, "")),) for n in names), ("configuration",)) for m in _META
    ]
    rows = meta_rows + rows
    return Table(
        ("parameter", "unit", *names, "source"),
        tuple(rows),
        caption="Parameters of every configuration",
        numeric=tuple(range(2, 2 + len(names))),
    )


def _sensor_table(p: Params) -> Table:
    reg = regions(p)
    rows = []
    for i, s in enumerate(p.sensors.sonars):
        member = [name for name, idx in (("left", reg.left), ("centre", reg.centre), ("right", reg.right)) if i in idx]
        rows.append(
            (
                (str(i),),
                (f"{s.x_m:.3f}",),
                (f"{s.y_m:.3f}",),
                (f"{s.height_m:.3f}",),
                (f"{s.delta_rad:.3f}",),
                (f"{math.degrees(s.delta_rad):.1f}",),
                (", ".join(member),),
            )
        )
    src = PARAM_SOURCES["sensors"]
    return Table(
        ("sonar", "x (m)", "y (m)", "height (m)", "delta (rad)", "delta (deg)", "regions (Eq. 9)"),
        tuple(rows),
        caption=f"Sonar array ({src.kind}: {src.where})",
        numeric=(0, 1, 2, 3, 4, 5),
    )


def ray_point(p: Params, i: int, r: float) -> tuple[float, float] | None:
    """Where sensor i's ray is at distance r from the robot centre (Eq. 5 inverted), if it gets there."""
    s, (k, c) = p.sensors[i], eq5_constants(p)
    roots = eq5_readings(k[i], c[i], r)
    if roots is None or roots[1] < 0:
        return None
    d = roots[1]
    return s.x_m + d * math.cos(s.delta_rad), s.y_m + d * math.sin(s.delta_rad)


def blind_spots(p: Params, radii: Sequence[float]) -> tuple[list[tuple[int, int, float, list[float | None]]], float]:
    """Adjacent ray pairs with their angular gap and the gap's width at each radius; and the rear gap."""
    order = sorted(range(len(p.sensors)), key=lambda i: p.sensors[i].delta_rad)
    pairs = []
    for a, b in zip(order, order[1:]):
        gap = p.sensors[b].delta_rad - p.sensors[a].delta_rad
        widths: list[float | None] = []
        for r in radii:
            pa, pb = ray_point(p, a, r), ray_point(p, b, r)
            widths.append(None if pa is None or pb is None else math.dist(pa, pb))
        pairs.append((a, b, gap, widths))
    span = p.sensors[order[-1]].delta_rad - p.sensors[order[0]].delta_rad
    return pairs, 2 * math.pi - span


def _blind_blocks(p: Params) -> list[Block]:
    radii = (zone_m(p), 1.0, 2.0)
    pairs, rear = blind_spots(p, radii)
    rows = tuple(
        ((f"{a} - {b}",), (f"{math.degrees(g):.1f}",), *((f"{w:.3f}" if w is not None else "-",) for w in ws))
        for a, b, g, ws in pairs
    )
    heights = sorted({s.height_m for s in p.sensors.sonars})
    return [
        Para(
            (
                "With one ray per sonar (the paper's idealisation and the ",
                Code("ray"),
                " model), an obstacle "
                "narrower than the gap between two neighbouring rays can stand between them unseen; the cone "
                "model narrows these gaps by its aperture. Widths are the distance between the two rays where "
                "they are at the given distance from the robot centre.",
            )
        ),
        Table(
            ("neighbouring sonars", "angle between rays (deg)", *(f"gap at {r:.2f} m (m)" for r in radii)),
            rows,
            caption="Between the beams (computed from the sensor array)",
            numeric=tuple(range(1, 2 + len(radii))),
        ),
        Bullets(
            (
                (
                    f"Behind the robot: no ray covers {math.degrees(rear):.1f} deg of directions (the rays span "
                    f"{math.degrees(2 * math.pi - rear):.1f} deg); Backward moves into space no sonar has looked at.",
                ),
                (
                    "Out of the beam plane: every sonar is mounted at "
                    + ", ".join(f"{h:.3f} m" for h in heights)
                    + " height; obstacles entirely below or above the beams (steps, table tops) are invisible to the "
                    "model and to the controller.",
                ),
                (
                    f"Beyond R_th = {p.threshold_m:g} m every distance reads as R_th, and raw readings are capped at "
                    f"range_max = {p.range_max_m:g} m.",
                ),
            )
        ),
    ]


#: Ranges (m) and obstacle radii (m) shown from a SENSE-BLIND result (a subset of its tables).
_BLIND_RANGES = (0.3, 0.5, 1.0)
_BLIND_RADII = (0.01, 0.016, 0.05)


def _hidden_to(gap: BlindGap, radius: float) -> str:
    reach = next((x for x in gap.reaches if x.radius_m == radius), None)
    if reach is None or math.isnan(reach.hidden_to_m):
        return "-"
    if math.isinf(reach.hidden_to_m):
        return "range_max"
    return f"{reach.hidden_to_m:.3f}" + ("" if reach.unseen_in_zone else f" (then read at D={reach.first_echo_m:.3f})")


def _proved_blind_rows(gaps: Sequence[BlindGap]) -> tuple[tuple[Text, ...], ...]:
    rows = []
    for gp in gaps:
        at = {p.range_m: p.radius_m for p in gp.points}
        heading = math.degrees(math.atan2(gp.direction[1], gp.direction[0]))
        rows.append(
            (
                (f"{gp.left} - {gp.right}",),
                (f"{heading:.1f}",),
                ("opens" if math.isinf(gp.closes_m) else f"{gp.closes_m:.3f}",),
                *((f"{at[r]:.4f}" if r in at else "-",) for r in _BLIND_RANGES),
                *((_hidden_to(gp, r),) for r in _BLIND_RADII),
            )
        )
    return tuple(rows)


def _proved_blind_blocks(results: Sequence[Result], zone: float) -> list[Block]:
    """The SENSE-BLIND results of this run: the blind gaps as proved, per configuration and beam model."""
    blocks: list[Block] = []
    for r in results:
        if not (r.id.startswith("SENSE-BLIND-") and isinstance(r.details, SymbolicDetails) and r.details.blind):
            continue
        header = (
            "gap between sonars",
            "bisector heading (deg)",
            "closes at (m)",
            *(f"largest hidden radius at {x:g} m (m)" for x in _BLIND_RANGES),
            *(f"r = {x:g} m hidden to (m)" for x in _BLIND_RADII),
        )
        caption = f"{r.id} ({r.variant}): {r.verdict.value}, from the sensor table and the beam aperture"
        blocks.append(Table(header, _proved_blind_rows(r.details.blind), caption=caption, numeric=tuple(range(1, len(header)))))
    if blocks:
        blocks.insert(
            0,
            Para(
                (
                    "Proved per beam model (",
                    Code("SENSE-BLIND-*"),
                    ", proofs/symbolic/blind.py): between two neighbouring beams, a circle centred on the gap's "
                    "bisector at the given range (m along the bisector from the body origin's foot; dead ahead, the "
                    "body x) is missed by every sonar when its radius is below the largest hidden radius. The last "
                    "columns give how far out a circle of that radius stays unseen (range_max: the gap never closes; "
                    "-: never hidden outside the body). Unless marked, such an obstacle is first read at a D_i of at "
                    f"least R + D_s = {zone:g} m and vanishes into the gap as the robot approaches, so the controller "
                    "never sees it inside its security zone: a limit of the sensing, not of the controller.",
                )
            ),
        )
    return blocks


def _search_blocks(results: Sequence[Result]) -> list[Block]:
    fuzz = [r for r in results if r.kind == "fuzz"]
    examples = sorted({r.details.examples for r in fuzz if isinstance(r.details, FuzzDetails)})
    blocks: list[Block] = [
        Para(
            (
                "A falsification result ",
                Code("not_refuted"),
                " means hypothesis generated that many examples (sonar "
                "vectors, worlds, starts and goals, steered toward low clearance) and none violated the property. It is "
                "not a proof and is never reported as ",
                Code("proved"),
                ": a failure that needs a world the strategies "
                "rarely draw, or more examples than were run, stays undetected. A counterexample, once found, is "
                "shrunk and saved as a scenario that replays bit for bit.",
            )
        )
    ]
    if examples:
        rng = f"{examples[0]}" if len(examples) == 1 else f"{examples[0]} to {examples[-1]}"
        found = sum(r.verdict is Verdict.refuted for r in fuzz)
        blocks.append(Para((f"In this run: {len(fuzz)} campaign(s) of {rng} example(s) each; {found} found a counterexample.",)))
    return blocks


def _sonar_blocks(results: Sequence[Result], models: Mapping[str, str]) -> list[Block]:
    used = sorted({s for r in results if (s := sonar_of(r))})
    if not used:
        return [
            Para(
                (
                    "No falsification campaign ran, so no sonar model was exercised in this run; z3 and sympy "
                    "reason about readings, not about how they arise.",
                )
            )
        ]
    items = tuple((Code(name), ": ", *rst(models.get(name) or "no description recorded")) for name in used)
    blocks: list[Block] = [
        Para(("Sonar models the campaigns searched with (from the simulator's own documentation):",)),
        Bullets(items),
    ]
    if "*" in models:
        blocks.append(Para(rst(models["*"])))
    return blocks


_SEMANTICS = (
    "z3 proves the rule tree over the real numbers, where comparisons are exact; the executable controller "
    "computes in IEEE-754 doubles. Where rounding could change a decision (a distance a hair from a threshold, "
    "NaN or infinite readings), the property is also encoded in z3's double-precision floating-point sort, and "
    "differential tests check that the z3 term, the scalar and the numpy controllers agree on every witness "
    "and on points on every threshold. Symbolic results hold over the reals unless they say otherwise."
)


_DOMAINS = {
    "sonar": "every reading in [0, range_max], as a working sonar returns",
    "nonfinite": "a reading may also be NaN or +-inf (a failed sonar or driver)",
    "double": "every reading is any IEEE double, negative and beyond range_max included",
}


#: What a command-level property's domain allows the goal distance and bearing (spec.commands).
_LOCALISATION = {
    "sonar": "; rho in [0, +inf], xi in [-pi, pi]",
    "nonfinite": "; rho in [0, +inf], xi in [-pi, pi]",
    "double": "; rho and xi any double too",
}


def _semantics_blocks(results: Sequence[Result]) -> list[Block]:
    blocks: list[Block] = [Para((_SEMANTICS,))]
    ran = {r.id for r in results if r.kind == "smt"}
    rows = tuple(
        ((Code(p.id),), (", ".join(p.semantics),), (Code(p.domain),), (_DOMAINS.get(p.domain, ""),))
        for p in CATALOGUE
        if p.id in ran
    ) + tuple(
        ((Code(p.id),), ("double",), (Code(p.domain),), (_DOMAINS.get(p.domain, "") + _LOCALISATION[p.domain],))
        for p in COMMANDS
        if p.id in ran
    )
    if rows:
        blocks.append(
            Table(
                ("property", "semantics", "input domain", "what the domain allows"),
                rows,
                caption="How each supervisor (spec/properties.py) and command-level (spec/commands.py) property "
                "of this run is encoded",
            )
        )
    return blocks


def ledger_section(ev: Evidence, sonar_models: Mapping[str, str]) -> Section:
    """The assumption ledger, from the run's parameters and results and the code's own documentation."""
    configs = {n: d for n, d in ev.run.params.items() if isinstance(d, Mapping)}
    blocks: list[Block] = []
    if configs:
        blocks.append(_params_table(configs))
        first = config_params(next(iter(configs.values())))
        blocks.append(
            Section(
                "ledger-readings",
                "Reading decisions",
                (
                    Para(("Where the paper is damaged or silent, navproof reads it as follows (spec/params.py):",)),
                    Bullets(tuple(rst(p) for p in paragraphs(Params.__doc__))),
                ),
            )
        )
        blocks.append(
            Section(
                "ledger-sonar",
                "Sonar array and sonar models",
                (_sensor_table(first), *_sonar_blocks(ev.run.results, sonar_models)),
            )
        )
        policies = sorted({str(d.get("policy")) for d in configs.values()})
        blocks.append(
            Section(
                "ledger-policy",
                "Direction policy",
                (
                    Para(
                        (
                            "The paper does not say which point each state steers toward; configurations use policy ",
                            *[Code(p) for p in policies],
                            " (nav_impl/policy.py):",
                        )
                    ),
                    Bullets(tuple(rst(p) for p in paragraphs(nav_impl.policy.__doc__))),
                ),
            )
        )
        blind = (*_blind_blocks(first), *_proved_blind_blocks(ev.run.results, zone_m(first)))
        blocks.append(Section("ledger-blind", "What the sonar cannot see", blind))
    blocks.append(Section("ledger-semantics", "Real and floating-point semantics", tuple(_semantics_blocks(ev.run.results))))
    blocks.append(Section("ledger-search", 'What "no counterexample in N examples" means', tuple(_search_blocks(ev.run.results))))
    return Section("ledger", "Assumption ledger", tuple(blocks))
