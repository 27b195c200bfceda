"""Controller bugs put below the tree, as rewrites of a pipeline's IR (spec.substitution replacements).

The five bugs issue 10's independent check put into the controller code, each written as a change
to the one-source pipeline (so every compiled form runs it): the scalar controller over-reads D_0
by 2 cm, the guard treats +inf as valid, the NaN check is dropped, mu is computed from the wrong
region, and the world bearing gamma is used where the body bearing xi belongs.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from typing import Any

from spec.params import Params
from spec.pipeline import Pipeline
from spec.regions import regions
from spec.rules import Add, And, Bearing, Cmp, Const, Invalid, Not, Or, Reading, ge, lt
from spec.supervisor import quantities

Mutant = Callable[[Pipeline, Params], Pipeline]


def rewrite(node: Any, swap: Callable[[Any], Any | None]) -> Any:
    """``node`` with every sub-node for which ``swap`` answers a replacement replaced (bottom-up rebuild)."""
    new = swap(node)
    if new is not None:
        return new
    if isinstance(node, tuple):
        return tuple(rewrite(x, swap) for x in node)
    if dataclasses.is_dataclass(node) and not isinstance(node, type):
        changes = {f.name: rewrite(getattr(node, f.name), swap) for f in dataclasses.fields(node)}
        return dataclasses.replace(node, **changes)
    return node


def over_read_d0(original: Pipeline, params: Params) -> Pipeline:
    """D_0 is read 2 cm too far."""
    return dataclasses.replace(original, distances=(Add(original.distances[0], Const(0.02)), *original.distances[1:]))


def _guard(original: Pipeline, invalid: Callable[[int], Any]) -> Pipeline:
    tree = rewrite(original.tree, lambda n: invalid(n.index) if isinstance(n, Invalid) else None)
    return dataclasses.replace(original, tree=tree)


def inf_valid(original: Pipeline, params: Params) -> Pipeline:
    """The guard accepts +inf: not (0 <= d <= inf)."""
    return _guard(original, lambda i: Not(And((ge(Reading(i), Const(0.0)), Cmp("<=", Reading(i), Const(math.inf))))))


def nan_check_dropped(original: Pipeline, params: Params) -> Pipeline:
    """The guard forgets NaN: d < 0 or d >= inf."""
    return _guard(original, lambda i: Or((lt(Reading(i), Const(0.0)), ge(Reading(i), Const(math.inf)))))


def mu_wrong_region(original: Pipeline, params: Params) -> Pipeline:
    """Eq. 15's mu scales by the centre region's minimum instead of the nearest echo."""
    q = quantities(regions(params))
    commands = rewrite(original.commands, lambda n: q.DC if n == q.Dmin else None)
    return dataclasses.replace(original, commands=commands)


def gamma_for_xi(original: Pipeline, params: Params) -> Pipeline:
    """The world bearing gamma = xi + theta steers, at a robot heading theta = pi/2."""
    commands = rewrite(original.commands, lambda n: Add(Bearing(), Const(math.pi / 2)) if isinstance(n, Bearing) else None)
    return dataclasses.replace(original, commands=commands)


#: Each bug and the command-level property it must break.
BUGS: dict[str, tuple[Mutant, str]] = {
    "over-read-d0": (over_read_d0, "CMD-NO-FORWARD-IN-ZONE"),
    "inf-valid": (inf_valid, "CMD-INVALID-STOP"),
    "nan-check-dropped": (nan_check_dropped, "CMD-INVALID-STOP"),
    "mu-wrong-region": (mu_wrong_region, "CMD-SPEED-SCALES"),
    "gamma-for-xi": (gamma_for_xi, "CMD-GOAL-HEADING"),
}
