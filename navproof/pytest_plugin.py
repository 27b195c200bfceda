"""pytest plugin: ``pytest --navproof tree.toml [--navproof-params robot.toml]`` runs a controller's
obligations as test items in the user's own CI.

Each obligation (symbolic, SMT, falsification at the CI budget) is one test item. ``proved``
passes as PROVED and ``not_refuted`` (a search or sample that found nothing) passes as NOT REFUTED,
so a search is never reported as a proof; a refutation that an acceptance file
(``--navproof-accept``, TOML as ``navproof-accept.toml``) binds to its finding is skipped with
the acceptance's reason; every other verdict (refuted, unknown, error) fails.
"""

from __future__ import annotations

from collections.abc import Generator, Iterator
from pathlib import Path
from typing import TYPE_CHECKING, Any

import pytest

if TYPE_CHECKING:
    from proofs.obligation import Obligation
    from proofs.run.acceptance import Acceptance
    from spec.configs import Selected

_RESULT = pytest.StashKey[Any]()


def pytest_addoption(parser: pytest.Parser) -> None:
    """The plugin's options."""
    group = parser.getgroup("navproof", "navproof controller obligations")
    group.addoption("--navproof", action="append", default=[], metavar="TREE", help="a controller file whose obligations to run")
    group.addoption("--navproof-params", metavar="FILE", help="robot parameter file (TOML) over navproof's own parameters")
    group.addoption("--navproof-accept", metavar="FILE", help="accepted findings (TOML, as navproof-accept.toml)")
    group.addoption("--navproof-only", nargs="+", default=[], metavar="PATTERN", help="only obligation ids matching a pattern")
    group.addoption("--navproof-examples", type=int, default=50, metavar="N", help="examples per falsification campaign")


def pytest_configure(config: pytest.Config) -> None:
    """Collect each controller file named on the command line."""
    for tree in config.getoption("navproof"):
        config.args.append(str(Path(tree).resolve()))


def pytest_collect_file(file_path: Path, parent: pytest.Collector) -> pytest.Collector | None:
    """A controller file named with --navproof becomes a collector of its obligations."""
    named = {Path(t).resolve() for t in parent.config.getoption("navproof")}
    if file_path.resolve() in named:
        return ControllerItems.from_parent(parent, path=file_path)
    return None


class ControllerItems(pytest.File):
    """One controller file: its obligations, one item each."""

    def collect(self) -> Iterator[pytest.Item]:
        from navproof import load_controller
        from proofs.obligation import select_obligations
        from proofs.run.catalogue import proof_obligations, search_obligations
        from spec.configs import REQUIREMENT, Config, Selected
        from spec.errors import NavproofError
        from spec.params import CORRECTED, load_params

        config = self.config
        try:
            ctl = load_controller(self.path)
            robot = config.getoption("navproof_params")
            params = CORRECTED if robot is None else load_params(robot, CORRECTED)
            ctl.tree(params)
        except NavproofError as exc:
            raise self.CollectError(str(exc)) from None
        sel: list[Selected] = [Selected(Config(ctl.name, ctl.name, ctl.law, ctl.policy, params, ours=True), REQUIREMENT)]
        examples = config.getoption("navproof_examples")
        obs = [*proof_obligations(sel), *search_obligations(sel, examples=examples, seed=0, sensors=("ray",), save_dir=None)]
        obs = select_obligations(obs, config.getoption("navproof_only"))
        accept = config.getoption("navproof_accept")
        acceptances = _acceptances(accept)
        for ob in obs:
            yield ObligationItem.from_parent(self, name=f"{ob.id}[{ob.variant or '-'}]", obligation=ob, acceptances=acceptances)


def _acceptances(path: str | None) -> tuple[Acceptance, ...]:
    from proofs.run.acceptance import load_acceptances

    return () if path is None else load_acceptances(path)


class ObligationItem(pytest.Item):
    """One obligation run at the CI budget; its verdict decides the test's outcome."""

    def __init__(self, *, obligation: Obligation, acceptances: tuple[Acceptance, ...], **kwargs: Any) -> None:
        super().__init__(**kwargs)
        self.obligation = obligation
        self.acceptances = acceptances

    def runtest(self) -> None:
        from proofs.cli.check import budgets
        from proofs.results import Verdict
        from proofs.run.acceptance import judge
        from proofs.run.runner import run

        budget = budgets(True, 0, 1)
        timeout = budget.proof_timeout_s if self.obligation.kind in ("symbolic", "smt") else budget.search_timeout_s
        (result,) = run([self.obligation], lambda ob: timeout, 1)
        self.stash[_RESULT] = result
        if result.verdict in (Verdict.proved, Verdict.not_refuted):
            return
        accepted = judge([result], self.acceptances).accepted
        if result.verdict is Verdict.refuted and accepted:
            pytest.skip(f"accepted risk: {accepted[0][1].reason}")
        raise ObligationFailed(result)

    def repr_failure(self, excinfo: pytest.ExceptionInfo[BaseException], style: Any = None) -> str:
        if isinstance(excinfo.value, ObligationFailed):
            r = excinfo.value.result
            witness = "" if r.witness is None else f"\nwitness: {r.witness}"
            return f"{r.id} ({r.variant}): {r.verdict.value}: {r.statement}\n{r.message}{witness}"
        return str(super().repr_failure(excinfo))

    def reportinfo(self) -> tuple[Path, int | None, str]:
        return self.path, None, f"navproof {self.obligation.kind} {self.obligation.id}"


class ObligationFailed(Exception):
    """An obligation's verdict fails its test: refuted without an acceptance, unknown or error."""

    def __init__(self, result: Any) -> None:
        super().__init__(result.id)
        self.result = result


@pytest.hookimpl(wrapper=True)
def pytest_runtest_makereport(
    item: pytest.Item, call: pytest.CallInfo[None]
) -> Generator[None, pytest.TestReport, pytest.TestReport]:
    """Carry the verdict on the report, so that a passing search is told apart from a proof."""
    report = yield
    if call.when == "call" and _RESULT in item.stash:
        report.user_properties.append(("navproof_verdict", item.stash[_RESULT].verdict.value))
    return report


def pytest_report_teststatus(report: pytest.TestReport, config: pytest.Config) -> tuple[str, str, str] | None:
    """``proved`` shows as PROVED (P), ``not_refuted`` as NOT REFUTED (n) in its own summary count."""
    if report.when != "call" or not report.passed:
        return None
    verdict = dict(report.user_properties).get("navproof_verdict")
    if verdict == "proved":
        return "proved", "P", "PROVED"
    if verdict == "not_refuted":
        return "not_refuted", "n", "NOT REFUTED"
    return None
