"""One check of a black box: each command-level property by proof where the symbolic mode settles
it and by property tests otherwise, and the closed-loop campaigns in the simulator."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field, replace
from functools import partial

from proofs.blackbox.evidence import BlackBoxReport, BlackBoxResult
from proofs.blackbox.falsify import SIM_PROPERTIES, falsify_property
from proofs.blackbox.function import BlackBox, black_box
from proofs.blackbox.judge import black_box_properties, not_applicable
from proofs.blackbox.properties import check_property
from proofs.blackbox.symbolic import CHECK_S, Symbolic, prove_property, symbolic_run, symbolisable
from proofs.fuzz.campaign import PROPERTIES
from proofs.obligation import Obligation, Outcome
from proofs.results import BLACKBOX
from proofs.smt.interpret import UnsupportedCode
from spec.commands import CommandProperty
from spec.configs import REQUIREMENT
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


@dataclass(frozen=True)
class Step:
    """One property of a black-box check, decided when it runs: what ``check_box`` runs in turn and
    ``navproof check --blackbox`` runs as one obligation each."""

    id: str
    statement: str
    decide: Callable[[], BlackBoxResult] = field(repr=False, compare=False)


@dataclass(frozen=True)
class Plan:
    """Every step of a black-box check, what does not apply (id, why), and the notes told with it."""

    steps: tuple[Step, ...]
    not_applicable: tuple[tuple[str, str], ...]
    notes: tuple[str, ...]


def _command_step(
    box: BlackBox, prop: CommandProperty, *, examples: int, seed: int, symbolic: bool, check_s: float
) -> BlackBoxResult:
    """By proof where the symbolic mode settles ``prop``, else by property tests (the message says why)."""
    reason = symbolisable(prop) or ("" if symbolic else "the symbolic mode is off")
    if not reason:
        sym = _symbolic(box)
        if isinstance(sym, Symbolic):
            got = prove_property(box, prop, sym, check_s=check_s)
            if isinstance(got, BlackBoxResult):
                return got
            reason = got
        else:
            reason = sym
    tested = check_property(box, prop, examples=examples, seed=seed)
    return _with_note(tested, f"symbolic mode: {reason}; tested instead")


def plan(
    box: BlackBox,
    *,
    examples: int = 500,
    episodes: int = 20,
    seed: int = 0,
    symbolic: bool = True,
    check_s: float = CHECK_S,
    sensor: str = "ray",
) -> Plan:
    """The steps of checking ``box`` (see ``check_function``), none of them run yet."""
    steps: list[Step] = []
    for prop in black_box_properties():
        decide = partial(_command_step, box, prop, examples=examples, seed=seed, symbolic=symbolic, check_s=check_s)
        steps.append(Step(prop.id, prop.statement, decide))
    if episodes > 0:
        for pid in SIM_PROPERTIES:
            decide = partial(falsify_property, box, pid, examples=episodes, seed=seed, sensor=sensor)
            steps.append(Step(pid, PROPERTIES[pid].statement, decide))
    return Plan(tuple(steps), not_applicable(), (SLOW_NOTE,) if episodes > 0 else ())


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
    """The report of ``box`` (see ``check_function``): every step of its plan, in turn."""
    p = plan(box, examples=examples, episodes=episodes, seed=seed, symbolic=symbolic, check_s=check_s, sensor=sensor)
    results: list[BlackBoxResult] = []
    for step in p.steps:
        if progress:
            progress(step.id)
        results.append(step.decide())
    return BlackBoxReport(box.name, tuple(results), p.not_applicable, p.notes)


#: Property-test examples and closed-loop episodes per property of a black box in ``navproof check``
#: (``fast``, the CI budget, and ``thorough``): the reference simulator runs an episode in Python.
CHECK_EFFORT = {"fast": (500, 20), "thorough": (5000, 200)}


def obligations(box: BlackBox, p: Plan) -> list[Obligation]:
    """Each step of ``p`` as one obligation of kind ``blackbox`` about ``box`` (a requirement),
    so ``navproof check --blackbox`` runs them on its lanes beside everything else."""
    return [
        Obligation(step.id, BLACKBOX, step.statement, REQUIREMENT, box.name, partial(_decide, step, box.name), stage=BLACKBOX)
        for step in p.steps
    ]


def _decide(step: Step, controller: str, budget_s: float) -> Outcome:
    # The step keeps its own budgets (z3 units, CPU seconds); the runner's kill is the backstop.
    r = step.decide()
    return Outcome(r.verdict, r.witness, r.message, r.details(controller))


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


__all__ = ["CHECK_EFFORT", "SLOW_NOTE", "Plan", "Step", "check_box", "check_function", "obligations", "plan"]
