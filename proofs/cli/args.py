"""Arguments shared by several subcommands: number lists, params and controller files, deferred choices."""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator, Sequence
from functools import cached_property
from pathlib import Path
from typing import TYPE_CHECKING, Any, overload

from spec.errors import InputError
from spec.params import Params, load_params

if TYPE_CHECKING:
    import argparse

    from proofs.run.acceptance import Acceptance
    from spec.configs import Selected
    from spec.propfile import PropertyFile


def float_list(text: str, name: str, count: int | None = None) -> list[float]:
    """Comma-separated floats; 'nan', 'inf' and '-inf' are accepted as numbers."""
    parts = [p.strip() for p in text.split(",")]
    values = []
    for p in parts:
        try:
            values.append(float(p))
        except ValueError:
            raise InputError(f"{name}={text!r}: {p!r} is not a number") from None
    if count is not None and len(values) != count:
        raise InputError(f"{name}={text!r}: expected {count} comma-separated numbers, got {len(values)}")
    return values


def finite_list(text: str, name: str, count: int) -> list[float]:
    """Like float_list, but every value must be finite."""
    values = float_list(text, name, count)
    if not all(math.isfinite(v) for v in values):
        raise InputError(f"{name}={text!r}: values must be finite")
    return values


def acceptances_arg(path: str | None) -> tuple[tuple[Acceptance, ...], str | None]:
    """The acceptances of ``--accept FILE``, or of the project file ``navproof-accept.toml`` in the
    current folder when it exists, and the file they came from; an acceptance naming an id no
    obligation has, or a proof obligation, is refused here, before any work."""
    from proofs.run.acceptance import DEFAULT_FILE, check_catalogue, load_acceptances
    from proofs.run.catalogue import catalogue_kinds

    if path is None:
        if not Path(DEFAULT_FILE).is_file():
            return (), None
        path = DEFAULT_FILE
    acceptances = load_acceptances(path)
    if acceptances:
        check_catalogue(acceptances, catalogue_kinds())
    return acceptances, path


def params_arg(path: str | None, base: Params) -> Params:
    """Params from ``--params FILE`` over ``base``, or ``base`` itself."""
    return base if path is None else load_params(path, base)


def add_variant_or_controller(p: argparse.ArgumentParser, **variant: Any) -> None:
    """``--variant`` (with the subcommand's own choices and default) or ``--controller FILE``, not both."""
    g = p.add_mutually_exclusive_group()
    g.add_argument("--variant", **variant)
    g.add_argument(
        "--controller",
        metavar="FILE",
        help="a controller file (spec/treefile.py format) to run instead of a built-in variant; "
        "--params then applies over navproof's own parameters",
    )


def selected_arg(args: argparse.Namespace) -> list[Selected]:
    """The configurations of ``--controller FILE`` (one, held to its requirements) or of
    ``--variant``, with ``--params`` applied."""
    from proofs.run.selection import select_configs, select_controller

    if args.controller:
        return select_controller(args.controller, args.params)
    return select_configs(args.variant, args.params)


#: Most worker lanes ``--jobs`` may ask for: each lane is a process that forks one more per check,
#: so a mistyped ``--jobs 100`` would fork far past any machine's cores instead of being refused.
MAX_JOBS = 16


def add_jobs_argument(p: argparse.ArgumentParser, default: int, why: str) -> None:
    """``--jobs N``: the parallel worker lanes of a run of obligations (``why`` explains the default)."""
    p.add_argument(
        "--jobs",
        type=int,
        default=default,
        metavar="N",
        help=f"parallel worker lanes, 1 to {MAX_JOBS} (default: %(default)s, {why})",
    )


def jobs_arg(args: argparse.Namespace) -> int:
    """``--jobs``, checked."""
    if not 1 <= args.jobs <= MAX_JOBS:
        raise InputError(f"jobs={args.jobs!r}: must be from 1 to {MAX_JOBS}")
    return int(args.jobs)


def add_properties_argument(p: argparse.ArgumentParser) -> None:
    """``--properties FILE``: the user's own properties (spec/propfile.py format)."""
    p.add_argument(
        "--properties",
        metavar="FILE",
        help="user-written properties (TOML, spec/propfile.py format) over the controller's quantities, proved by z3; "
        "or the name of a properties file a plugin added",
    )


def properties_arg(path: str | None, sel: Sequence[Selected]) -> PropertyFile | None:
    """The properties file of ``--properties``, checked against the first selected controller's names."""
    if path is None:
        return None
    from navproof.plugins import PROPERTY_FILES, when_missing
    from spec.propfile import load_properties
    from spec.supervisor import controller

    names = controller(sel[0].config.variant)
    return when_missing(lambda: load_properties(PROPERTY_FILES.get(path, path), names))  # or a plugin's file by name


class DeferredChoices(Sequence[str]):
    """argparse choices read only when argparse needs them (to check a value or print a
    subcommand's help), so that registering the parser imports nothing heavy. Give the argument
    a ``metavar``: argparse formats the metavar (from the choices, without one) at registration."""

    def __init__(self, read: Callable[[], Sequence[str]]) -> None:
        self._read = read

    @cached_property
    def _choices(self) -> tuple[str, ...]:
        return tuple(self._read())

    @overload
    def __getitem__(self, i: int) -> str: ...

    @overload
    def __getitem__(self, i: slice) -> Sequence[str]: ...

    def __getitem__(self, i: int | slice) -> str | Sequence[str]:
        return self._choices[i]

    def __len__(self) -> int:
        return len(self._choices)

    def __iter__(self) -> Iterator[str]:
        return iter(self._choices)

    def __contains__(self, value: object) -> bool:
        return value in self._choices


def sonar_models() -> tuple[str, ...]:
    """The simulator's sonar model names and plugins' presets (importing the simulator, hence numpy)."""
    from nav_impl.sim.sonar import PLUGIN_PRESETS, SONAR_MODELS
    from navproof.plugins import install

    install()
    return (*SONAR_MODELS, *PLUGIN_PRESETS)
