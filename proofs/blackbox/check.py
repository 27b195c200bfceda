"""One check of a black box: each command-level property by proof where the symbolic mode settles
it and by property tests otherwise, and the closed-loop campaigns in the simulator."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace

from proofs.blackbox.evidence import BlackBoxReport, BlackBoxResult
from proofs.blackbox.falsify import SIM_PROPERTIES, falsify_property
from proofs.blackbox.function import BlackBox, black_box
from proofs.blackbox.judge import applies
from proofs.blackbox.properties import check_property
from proofs.blackbox.symbolic import CHECK_S, Symbolic, prove_property, symbolic_run, symbolisable
from proofs.smt.interpret import UnsupportedCode
from spec.commands import CATALOGUE
from spec.params import CORRECTED, Params

#: Told with every black-box report: why its campaigns are small.
SLOW_NOTE = (
    "closed-loop campaigns of a black box run the reference simulator in Python: the compiled loop "
    "(nav_impl.fast) cannot call a user's function, so an episode is about 100x slower than a built-in controller's"
)

Progress = Callable[[str], None]


def _symbolic(box: BlackBox) -> Symbolic | str:
    try:
        return symbolic_run(box)
    except UnsupportedCode as exc:
        return f"the function leaves the arithmetic the symbolic mode runs ({exc})"


def check_box(
    box: BlackBox,
    *,
    examples: int = 500,
    episodes: int = 20,
    seed: int = 0,
    symbolic: bool = True,
    check_s: float = CHECK_S,
    sensor: str = "ray",
    progress: Progress | None = None,
) -> BlackBoxReport:
    """The report of ``box`` (see ``check_function``)."""
    sym: Symbolic | str = _symbolic(box) if symbolic else "the symbolic mode is off"
    results: list[BlackBoxResult] = []
    skipped: list[tuple[str, str]] = []
    for prop in CATALOGUE:
        if why := applies(prop):
            skipped.append((prop.id, why))
            continue
        if progress:
            progress(prop.id)
        reason = symbolisable(prop) or (sym if isinstance(sym, str) else "")
        if not reason and isinstance(sym, Symbolic):
            got = prove_property(box, prop, sym, check_s=check_s)
            if isinstance(got, BlackBoxResult):
                results.append(got)
                continue
            reason = got
        tested = check_property(box, prop, examples=examples, seed=seed)
        results.append(_with_note(tested, f"symbolic mode: {reason}; tested instead"))
    if episodes > 0:
        for pid in SIM_PROPERTIES:
            if progress:
                progress(pid)
            results.append(falsify_property(box, pid, examples=episodes, seed=seed, sensor=sensor))
    notes = (SLOW_NOTE,) if episodes > 0 else ()
    return BlackBoxReport(box.name, tuple(results), tuple(skipped), notes)


def _with_note(r: BlackBoxResult, note: str) -> BlackBoxResult:
    return replace(r, message=f"{r.message} ({note})")


def check_function(
    function: object,
    params: Params | None = None,
    *,
    name: str = "",
    examples: int = 500,
    episodes: int = 20,
    seed: int = 0,
    symbolic: bool = True,
    sensor: str = "ray",
) -> BlackBoxReport:
    """Check a black box ``decide(readings, goal, pose) -> (v, omega)`` on ``params`` (navproof's
    own by default): the command-level catalogue, proved by z3 where the function is plain
    arithmetic and tested by hypothesis with ``examples`` per property otherwise, and ``episodes``
    closed-loop episodes per campaign (0: none). ``BlackBoxError`` when the interface is wrong."""
    box = black_box(function, params or CORRECTED, name)
    return check_box(box, examples=examples, episodes=episodes, seed=seed, symbolic=symbolic, sensor=sensor)


__all__ = ["SLOW_NOTE", "check_box", "check_function"]
