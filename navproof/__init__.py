"""navproof's public Python API: bring a controller file and a robot, get typed evidence.

    import navproof
    ctl = navproof.load_controller("tree.toml")           # spec.treefile format, one-line errors
    proofs = navproof.prove(ctl, "robot.toml")            # symbolic + SMT obligations -> RunResults
    mine = navproof.prove(ctl, properties="props.toml")   # your own properties (spec/propfile.py) too
    search = navproof.falsify(ctl, "robot.toml")          # falsification campaigns -> RunResults
    episode = navproof.simulate(ctl, "robot.toml")        # one episode in the paper's world -> Episode
    evidence = navproof.report(ctl, "robot.toml", "out")  # everything ``navproof check`` runs, report written
    found = navproof.check_function(decide, params)         # a black-box Python decide(readings, goal, pose)

Results are the frozen records of proofs/results.py (``RunResults``, ``Result``, ``Verdict``);
everything not named in ``__all__`` is internal and may change.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace
from pathlib import Path
from typing import TYPE_CHECKING

from proofs.blackbox.evidence import BlackBoxReport, BlackBoxResult
from proofs.results import Result, RunResults, Verdict
from spec.configs import REQUIREMENT, Config, Selected
from spec.params import CORRECTED, Params, load_params
from spec.treefile import ControllerFile
from spec.treefile import load_controller as _load_file

if TYPE_CHECKING:
    from nav_impl.sim.episode import Episode
    from proofs.obligation import Obligation
    from proofs.report.evidence import Evidence

Robot = Params | str | Path | None


def load_controller(path: str | Path) -> ControllerFile:
    """Read and check a controller file and make it available by its name to every backend."""
    from navproof.plugins import when_missing
    from spec.supervisor import register

    ctl = when_missing(lambda: _load_file(path))  # a controller file may name a plugin's law or policy
    register(ctl)
    return ctl


def _selected(controller: ControllerFile, robot: Robot) -> list[Selected]:
    from spec.supervisor import register, variant_tree

    params = robot if isinstance(robot, Params) else CORRECTED if robot is None else load_params(robot, CORRECTED)
    variant_tree(register(controller), params)  # a sensor array the file's regions cannot use fails here
    return [Selected(Config(controller.name, controller.name, controller.law, controller.policy, params, ours=True), REQUIREMENT)]


def _run(sel: list[Selected], obligations: Sequence[Obligation], timeout_s: float, jobs: int) -> RunResults:
    from proofs.run.record import run_record
    from proofs.run.runner import run

    return run_record(run(obligations, lambda ob: timeout_s, jobs), sel)


def prove(
    controller: ControllerFile,
    robot: Robot = None,
    *,
    properties: str | Path | None = None,
    only: Sequence[str] = (),
    timeout_s: float = 60.0,
    jobs: int = 1,
) -> RunResults:
    """The symbolic (sympy) and SMT (z3) obligations of ``controller`` on ``robot`` (a Params, a
    parameter file over navproof's own parameters, or None for those), and those of a
    ``properties`` file (spec/propfile.py format) over the controller's quantities; ``only``: id patterns."""
    from proofs.obligation import select_obligations
    from proofs.run.catalogue import proof_obligations
    from proofs.smt.userprops import obligations as user_obligations
    from spec.propfile import load_properties

    sel = _selected(controller, robot)
    found = proof_obligations(sel)
    if properties is not None:
        found += user_obligations(sel, load_properties(properties, controller))
    return _run(sel, select_obligations(found, only), timeout_s, jobs)


def falsify(
    controller: ControllerFile,
    robot: Robot = None,
    *,
    examples: int = 50,
    seed: int = 0,
    sensors: Sequence[str] = ("ray",),
    properties: str | Path | None = None,
    only: Sequence[str] = (),
    timeout_s: float = 120.0,
    jobs: int = 1,
) -> RunResults:
    """Falsification campaigns (collisions, deadlocks), the paper's experiment and, with a
    ``properties`` file, each of its never and command properties monitored on every control
    period (``<ID>-SIM-<SENSOR>``); a campaign that finds nothing is ``not_refuted``, never ``proved``."""
    from proofs.fuzz.monitor import obligations as user_campaigns
    from proofs.obligation import select_obligations
    from proofs.run.catalogue import search_obligations
    from spec.propfile import load_properties

    sel = _selected(controller, robot)
    _known_sensors(sensors)
    obs = search_obligations(sel, examples=examples, seed=seed, sensors=sensors, save_dir=None)
    if properties is not None:
        pf = load_properties(properties, controller)
        obs += user_campaigns(sel, pf, examples=examples, seed=seed, sensors=sensors, save_dir=None)
    return _run(sel, select_obligations(obs, only), timeout_s, jobs)


def _known_sensors(names: Sequence[str]) -> None:
    """Each sonar model name known, a plugin's preset included (the plugins are scanned on a miss)."""
    from nav_impl.sim.sonar import sonar_model
    from navproof.plugins import when_missing

    when_missing(lambda: [sonar_model(n) for n in names])


def simulate(controller: ControllerFile, robot: Robot = None, *, sensor: str = "ray") -> Episode:
    """One closed-loop episode of ``controller`` in the paper's reconstructed Section 4 world."""
    from proofs.fuzz.paper import paper_scenario

    _known_sensors((sensor,))
    return paper_scenario(_selected(controller, robot)[0].config, sensor).run()


def report(controller: ControllerFile, robot: Robot = None, out_dir: str | Path = "reports", *, fast: bool = True) -> Evidence:
    """Everything ``navproof check --controller`` runs, with the report written to ``out_dir``."""
    from proofs.cli.check import budgets, execute

    sel = _selected(controller, robot)
    budget = replace(budgets(fast, 0, 1), jobs=1)
    return execute(sel, budget, out_dir, selection_name=controller.name, command=f"navproof.report({controller.origin!r})")


def check_function(
    function: object,
    robot: Robot = None,
    *,
    examples: int = 500,
    episodes: int = 20,
    seed: int = 0,
    symbolic: bool = True,
) -> BlackBoxReport:
    """A black-box Python ``decide(readings, goal, pose) -> (v, omega)`` on ``robot``: the
    command-level properties proved by z3 where the function is plain arithmetic and property-tested
    (``examples`` each) otherwise, and ``episodes`` reference-simulator episodes per closed-loop
    campaign; the report keeps proof and testing apart. ``BlackBoxError`` when the interface is wrong."""
    from proofs.blackbox.check import check_function as check

    params = robot if isinstance(robot, Params) else CORRECTED if robot is None else load_params(robot, CORRECTED)
    return check(function, params, examples=examples, episodes=episodes, seed=seed, symbolic=symbolic)


__all__ = [
    "BlackBoxReport",
    "BlackBoxResult",
    "ControllerFile",
    "Result",
    "RunResults",
    "Verdict",
    "check_function",
    "falsify",
    "load_controller",
    "prove",
    "report",
    "simulate",
]
