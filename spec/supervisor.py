"""The paper's if-then supervisor (Section 3.1): three rule trees (printed, prose, corrected)
loaded from the controller files in spec/trees/, and the quantities the property catalogue uses.

Every tree is wrapped in the same fail-safe guard (any invalid raw reading -> Pause) before it is
compiled, so the guard is part of what z3 proves and what the controller runs.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache
from pathlib import Path

from spec.dsred import reduced
from spec.errors import InputError
from spec.params import Params
from spec.regions import Regions, regions
from spec.rules import Add, Branch, Dist, Invalid, Leaf, Min, Named, Or, Param, State, Tree
from spec.substitution import replacement
from spec.treefile import ControllerFile, load_controller

VARIANTS = ("printed", "prose", "corrected", "corrected-stateful")


@dataclass(frozen=True)
class Quantities:
    """The named quantities of Eq. 9 and the parameters the rules compare them with."""

    DL: Named
    DC: Named
    DR: Named
    Dmin: Named
    D_corner_left: Dist
    D_corner_right: Dist
    zone: Add
    op1: Param
    op2: Param
    dbar: Param
    goal_tol: Param


def quantities(reg: Regions) -> Quantities:
    """Eq. 9's DL, DC, DR, Dmin as named min-expressions over the derived index sets."""

    def named_min(name: str, idx: tuple[int, ...]) -> Named:
        return Named(name, Min(tuple(Dist(i) for i in idx)))

    return Quantities(
        DL=named_min("DL", reg.left),
        DC=named_min("DC", reg.centre),
        DR=named_min("DR", reg.right),
        Dmin=named_min("Dmin", reg.all),
        D_corner_left=Dist(reg.corner_pair[0]),
        D_corner_right=Dist(reg.corner_pair[1]),
        zone=Add(Param("robot_radius_m"), Param("security_distance_m")),
        op1=Param("op1_m"),
        op2=Param("op2_m"),
        dbar=Param("dbar_m"),
        goal_tol=Param("goal_tol_m"),
    )


#: The shipped tree files, the only source of the paper's trees.
TREES = Path(__file__).with_name("trees")


@cache
def builtin(variant: str) -> ControllerFile:
    """The shipped controller file of a built-in variant."""
    if variant not in VARIANTS:
        raise InputError(f"variant={variant!r}: expected one of {', '.join(VARIANTS)}")
    return load_controller(TREES / f"{variant}.toml")


#: User controllers by name (this process; a forked worker lane inherits them). Every consumer of
#: a variant (the pipeline, the compiled caches, the z3 model, the simulator) looks trees up by
#: name, so a registered controller runs wherever a built-in one does.
_USER: dict[str, ControllerFile] = {}


def register(controller: ControllerFile) -> str:
    """Make a user controller available under its name; returns the name."""
    if controller.name in VARIANTS:
        raise InputError(f"{controller.origin}: name: {controller.name!r} is a built-in variant's name; choose another")
    known = _USER.get(controller.name)
    # The same text read again (from another path, say) replaces the entry; other text may not.
    if known is not None and known.source != controller.source:
        raise InputError(f"{controller.origin}: name: {controller.name!r} is already taken by {known.origin!r}")
    _USER[controller.name] = controller
    return controller.name


def user_controllers() -> tuple[ControllerFile, ...]:
    """The registered user controllers, in registration order."""
    return tuple(_USER.values())


def controller(variant: str) -> ControllerFile:
    """The controller file of a built-in variant or of a registered user controller."""
    if variant in _USER:
        return _USER[variant]
    if variant not in VARIANTS:
        raise InputError(f"variant={variant!r}: expected one of {', '.join([*VARIANTS, *_USER])}")
    return builtin(variant)


def guard(tree: Tree, n_sensors: int) -> Tree:
    """The fail-safe wrapper: any invalid raw reading -> Pause, else ``tree``."""
    return Branch(Or(tuple(Invalid(i) for i in range(n_sensors))), Leaf(State.Pause), tree)


def variant_tree(variant: str, params: Params) -> Tree:
    """The unguarded rule tree of ``variant`` for the sensor array of ``params``."""
    return controller(variant).tree(params)


def written_tree(variant: str, params: Params) -> Tree:
    """The guarded tree as written here, ignoring any substitution: guard(variant_tree), with the
    passage reduction of D_s (spec.dsred) when ``params`` asks for it."""
    tree = reduced(variant_tree(variant, params), params, quantities(regions(params)))
    return guard(tree, len(params.sensors))


def supervisor_tree(variant: str, params: Params) -> Tree:
    """The guarded tree that every backend compiles: the substituted pipeline's tree while a
    substitution for ``variant`` is in force (``spec.substitution``), else ``written_tree``."""
    if replacement(variant) is None:
        return written_tree(variant, params)
    from spec.pipeline import pipeline

    return pipeline(variant, params).tree


__all__ = [
    "TREES",
    "VARIANTS",
    "Quantities",
    "builtin",
    "controller",
    "guard",
    "register",
    "quantities",
    "supervisor_tree",
    "variant_tree",
    "written_tree",
]
