"""Mutants of a whole pipeline (``spec.pipeline``), each with a stable id and a one-line description.

Layers: ``tree`` (slips in the guarded rule tree: ``proofs.mutation.mutants``), ``pipeline``
(slips below the tree: the Eq. 5 distances, the direction policy and the velocity law of each
state's command, the sensor table and the robot's dimensions as the controller reads them).
A mutant is data (picklable, hashable); ``apply`` is a ``spec.substitution.Replacement``: it
re-derives the slip from whatever original pipeline a consumer asks for (another velocity law,
the same parameters), so every consumer sees the same slip, or the original where it has none.
"""

from __future__ import annotations

import hashlib
import math
import re
from collections.abc import Iterator
from dataclasses import dataclass, field, replace

from proofs.mutation import _Slips, mutants, redefine
from spec.derived import param_values
from spec.errors import NavproofError
from spec.params import Params
from spec.pipeline import Command, Pipeline, eq5_distance
from spec.regions import regions
from spec.rules import Const, Expr, Fold, Param, Rebuild, State
from spec.sensors import SensorArray
from spec.supervisor import quantities, written_tree

LAYERS = ("tree", "pipeline")


@dataclass(frozen=True)
class PipelineMutant:
    """One slip in one part of a configuration's pipeline: ``part`` is ``tree``, ``distance[i]``,
    ``command`` (the law and policy, the same slip in every state that has it) or ``params``;
    ``path`` the tree node path (tree slips only). ``mutated`` is the configuration's pipeline
    with the slip, at ``params`` with ``law`` and ``policy``."""

    variant: str
    layer: str
    part: str
    operator: str
    path: str
    description: str
    params: Params = field(repr=False)
    law: str
    policy: str
    mutated: Pipeline = field(repr=False, compare=False, hash=False)

    @property
    def id(self) -> str:
        """Stable across runs and across other mutants: the part, operator and a digest of the slip."""
        digest = hashlib.sha1(f"{self.part}|{self.path}|{self.operator}|{self.description}".encode()).hexdigest()[:8]
        return f"MUT-{self.part.upper()}-{self.operator.upper()}-{digest}"

    @property
    def line(self) -> str:
        """The mutant in one line: where, and what changed."""
        where = self.part + (f" at {self.path or 'root'}" if self.part == "tree" else "")
        return f"{where}: {self.description}"

    def apply(self, original: Pipeline, params: Params, law: str, policy: str) -> Pipeline:
        """A ``spec.substitution.Replacement``: the pipeline asked for, with this slip where it has
        it (a tree slip under any law and policy; a command slip only under the mutant's own)."""
        if params != self.params:
            return original
        if (law, policy) == (self.law, self.policy):
            return self.mutated
        if self.part == "command":
            return original
        return replace(original, tree=self.mutated.tree, distances=self.mutated.distances)


def pipeline_mutants(
    variant: str, original: Pipeline, params: Params, law: str, policy: str, layers: tuple[str, ...] = LAYERS
) -> list[PipelineMutant]:
    """Every mutant of ``original`` (the pipeline of ``variant`` at ``params`` with ``law`` and
    ``policy``) in ``layers``, in a fixed order; a description repeated within a part is numbered."""
    out: list[PipelineMutant] = []
    for part in ("tree", "distances", "command", "params"):
        layer = "tree" if part == "tree" else "pipeline"
        if layer not in layers:
            continue
        seen: dict[tuple[str, str, str], int] = {}
        for name, op, path, desc, pipe in _part(variant, part, original, params):
            key = (name, path, f"{op}|{desc}")
            seen[key] = seen.get(key, 0) + 1
            text = desc if seen[key] == 1 else f"{desc} (#{seen[key]})"
            out.append(PipelineMutant(variant, layer, name, op, path, text, params, law, policy, pipe))
    return out


_Slip = tuple[str, str, str, str, Pipeline]  # part name, operator, path, description, mutated pipeline


def _part(variant: str, part: str, original: Pipeline, params: Params) -> Iterator[_Slip]:
    if part == "tree":
        for m in mutants(original.tree, params):
            yield "tree", m.operator, m.path, m.description, replace(original, tree=m.tree)
    elif part == "distances":
        for i, e in enumerate(original.distances):
            for op, desc, new in _expr_slips(e, params):
                yield f"distance[{i}]", op, "", desc, replace(original, distances=_at(original.distances, i, new))
    elif part == "command":
        for op, desc, pipe in _command_slips(original, params):
            yield "command", op, "", desc, pipe
    else:
        for op, desc, mp in _params_slips(params):
            yield "params", op, "", desc, _at_params(variant, original, params, mp)


def _at(xs: tuple[Expr, ...], i: int, new: Expr) -> tuple[Expr, ...]:
    return xs[:i] + (new,) + xs[i + 1 :]


def _expr_slips(e: Expr, params: Params) -> Iterator[tuple[str, str, Expr]]:
    slips = _Slips(param_values(params), len(params.sensors))
    yield from Fold(slips).expr(e)
    for variants in slips.quantities.values():
        for op, desc, new in variants:
            yield op, desc, redefine(new).expr(e)


_TAG = re.compile(r"\[(" + "|".join(s.value for s in State) + r")\]")


def _command_slips(original: Pipeline, params: Params) -> Iterator[tuple[str, str, Pipeline]]:
    """Slips in the velocity law and the direction policy. The law is one function called for every
    moving state, so a slip in it is one mutant that changes every state's command where it occurs
    (matched by its description with the state's tag taken out); a slip only one state has (its
    steering point) changes that state alone. The region minima's own slips are the tree's."""
    q = quantities(regions(params))
    regional = {"DL": q.DL, "DC": q.DC, "DR": q.DR, "Dmin": q.Dmin}
    groups: dict[tuple[str, str], dict[State, tuple[Expr, Expr]]] = {}
    for cmd in original.commands:
        slips = _Slips(param_values(params), len(params.sensors), regional)
        fold = Fold(slips)
        found: list[tuple[str, str, Expr, Expr]] = []
        for which, e in (("v", cmd.v), ("omega", cmd.omega)):
            for op, desc, new in fold.expr(e):
                found.append((op, f"{which}: {desc}", new, cmd.omega) if which == "v" else (op, f"{which}: {desc}", cmd.v, new))
        for name, variants in slips.quantities.items():
            if name in regional:
                continue
            for op, desc, new in variants:
                fold_new = redefine(new)
                found.append((op, desc, fold_new.expr(cmd.v), fold_new.expr(cmd.omega)))
        for op, desc, v, w in found:
            groups.setdefault((op, _TAG.sub("[state]", desc)), {}).setdefault(cmd.state, (v, w))
    for (op, desc), by_state in groups.items():
        commands = tuple(Command(c.state, *by_state[c.state]) if c.state in by_state else c for c in original.commands)
        states = ", ".join(s.value for s in by_state)
        yield op, f"{desc} [{states}]", replace(original, commands=commands)


def _params_slips(params: Params) -> Iterator[tuple[str, str, Params]]:
    """The sensor table (an angle's sign, a position's coordinates swapped) and the robot's dimensions
    as the controller would read them; a table the region partition cannot use is no mutant."""
    sonars = params.sensors.sonars
    for i, s in enumerate(sonars):
        for op, desc, new in (
            ("sensor-angle", f"sensor {i}: delta {s.delta_rad!r} -> {-s.delta_rad!r}", replace(s, delta_rad=-s.delta_rad)),
            ("sensor-position", f"sensor {i}: (x, y) = ({s.x_m!r}, {s.y_m!r}) swapped", replace(s, x_m=s.y_m, y_m=s.x_m)),
        ):
            if new == s:
                continue
            mp = params.replace(sensors=SensorArray(sonars[:i] + (new,) + sonars[i + 1 :]))
            try:
                regions(mp)
            except NavproofError:
                continue
            yield op, desc, mp
    if params.length_m != params.width_m:
        yield (
            "robot-dimensions",
            f"length {params.length_m!r} and width {params.width_m!r} swapped",
            params.replace(length_m=params.width_m, width_m=params.length_m),
        )


class _Frozen(Rebuild):
    """Parameters replaced by fixed values (those a mutated table or dimension changes)."""

    def __init__(self, values: dict[str, float]) -> None:
        self.values = values

    def param(self, node: Param) -> Expr:
        return Const(self.values[node.name]) if node.name in self.values else node


def _at_params(variant: str, original: Pipeline, params: Params, mutated: Params) -> Pipeline:
    """The controller computed as if ``mutated`` were the robot, run on the robot of ``params``:
    Eq. 5 and the regions of the mutated table, every parameter value the mutation changes fixed."""
    old, new = param_values(params), param_values(mutated)
    changed = {k: v for k, v in new.items() if not (v == old[k] or (math.isnan(v) and math.isnan(old[k])))}
    fold = Fold(_Frozen(changed))
    tree = written_tree(variant, mutated) if mutated.sensors != params.sensors else original.tree
    distances = tuple(eq5_distance(mutated, i) for i in range(len(original.distances)))
    return Pipeline(
        distances=tuple(fold.expr(e) for e in distances),
        tree=fold.tree(tree),
        invalid=original.invalid,
        reported=original.reported,
        commands=tuple(Command(c.state, fold.expr(c.v), fold.expr(c.omega)) for c in original.commands),
    )


__all__ = ["LAYERS", "PipelineMutant", "pipeline_mutants"]
