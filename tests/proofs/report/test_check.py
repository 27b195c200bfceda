"""``navproof check``: a real small run writes a complete report; bad input is one line and exit 2."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
import xml.etree.ElementTree as ET
from collections.abc import Callable
from pathlib import Path

import pytest

from proofs.cli import main
from proofs.records import FuzzWitness
from proofs.report.evidence import Evidence
from proofs.results import RunResults
from proofs.schema import encode

#: The tests of the small real run (here and in test_browser.py) share one xdist worker, which makes it once.
ONE_WORKER = pytest.mark.xdist_group("real_run")

SECTIONS = ("summary", "ledger", "equations", "supervisor", "falsification", "experiment", "run")


@pytest.mark.slow
@ONE_WORKER
def test_report_files_are_written(real_run: tuple[Evidence, Path]) -> None:
    """The run publishes report.html, report.md, results.json and junit.xml and no staging folder."""
    _, out = real_run
    assert {"report.html", "report.md", "results.json", "junit.xml"} <= {p.name for p in out.iterdir()}
    assert not [p for p in out.iterdir() if p.name.startswith(".")]


@pytest.mark.slow
@ONE_WORKER
def test_results_json_is_the_run(real_run: tuple[Evidence, Path]) -> None:
    """results.json reads back as the same obligations and verdicts the run judged."""
    ev, out = real_run
    back = RunResults.from_json(json.loads((out / "results.json").read_text()))
    assert [(r.id, r.variant, r.verdict) for r in back.results] == [(r.id, r.variant, r.verdict) for r in ev.run.results]


@pytest.mark.slow
@ONE_WORKER
def test_results_json_round_trips_every_record(real_run: tuple[Evidence, Path]) -> None:
    """results.json reads back as the same typed witness and details for every obligation (nan compared as text)."""
    ev, out = real_run
    back = RunResults.from_json(json.loads((out / "results.json").read_text()))

    def records(rs: tuple) -> list:
        return [(type(r.witness), encode(r.witness), type(r.details), encode(r.details)) for r in rs]

    assert records(back.results) == records(ev.run.results)


@pytest.mark.slow
@ONE_WORKER
def test_every_kind_ran(real_run: tuple[Evidence, Path]) -> None:
    """The small run has symbolic, SMT, falsification and simulation results, all decided."""
    ev, _ = real_run
    assert {r.kind for r in ev.run.results} == {"symbolic", "smt", "fuzz", "sim"}


@pytest.mark.slow
@ONE_WORKER
def test_junit_counts_agree_with_exit_code(real_run: tuple[Evidence, Path]) -> None:
    """JUnit has a failure or error exactly when the run's exit code is 1."""
    ev, out = real_run
    root = ET.parse(out / "junit.xml").getroot()
    failed = sum(int(s.get("failures", 0)) + int(s.get("errors", 0)) for s in root.iter("testsuite"))
    assert (failed > 0) == (ev.exit_code == 1)


@pytest.mark.slow
@ONE_WORKER
def test_markdown_has_every_section(real_run: tuple[Evidence, Path]) -> None:
    """report.md carries every section of the report."""
    md = (real_run[1] / "report.md").read_text()
    assert all(f'<a id="{s}"></a>' in md for s in SECTIONS)


@pytest.mark.slow
@ONE_WORKER
def test_counterexamples_are_published_and_named(real_run: tuple[Evidence, Path]) -> None:
    """Every refuted campaign's scenario file is in the report folder and named in report.html."""
    ev, out = real_run
    html = (out / "report.html").read_text()
    files = [r.witness.scenario for r in ev.run.results if isinstance(r.witness, FuzzWitness)]
    assert all((out / "scenarios" / f).is_file() and f"scenarios/{f}" in html for f in files)


@pytest.mark.parametrize(
    "argv",
    [
        ["--jobs", "0"],
        ["--variant", "bogus"],
        ["--only", "NO-SUCH-OBLIGATION"],
        ["--params", "/nonexistent.toml"],
        ["--accept", "/nonexistent.toml"],
    ],
)
def test_bad_input_is_one_line_exit_2(capsys: pytest.CaptureFixture[str], tmp_path: Path, argv: list[str]) -> None:
    """Usage and input errors exit 2 with exactly one line on stderr."""
    assert main(["check", "--fast", "--out", str(tmp_path), *argv]) == 2
    err = [line for line in capsys.readouterr().err.splitlines() if line.startswith("navproof: error:")]
    assert len(err) == 1


def test_malformed_acceptance_file_is_exit_2(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    """An acceptance without a reason is rejected before anything runs."""
    f = tmp_path / "accept.toml"
    f.write_text(
        'format_version = 2\n[[accept]]\nid = "SIM-NO-DEADLOCK-RAY"\nvariant = "corrected"\nsonar = "ray"\n'
        'failure = "deadlock"\ndeadlock = "no_progress"\n'
    )
    assert main(["check", "--fast", "--out", str(tmp_path / "r"), "--accept", str(f)]) == 2
    assert "reason=None" in capsys.readouterr().err


def test_failed_run_keeps_previous_report(tmp_path: Path) -> None:
    """A run that stops with an error leaves the previous report untouched and no staging folder."""
    (tmp_path / "report.html").write_text("previous")
    assert main(["check", "--fast", "--out", str(tmp_path), "--only", "NO-SUCH-OBLIGATION"]) == 2
    assert (tmp_path / "report.html").read_text() == "previous"
    assert [p.name for p in tmp_path.iterdir()] == ["report.html"]


def _live(pgid: int) -> list[int]:
    """Live (not zombie) processes of a process group, from /proc."""
    out = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()  # state, ppid, pgrp, ...
        except OSError:
            continue
        if int(fields[2]) == pgid and fields[0] != "Z":
            out.append(int(stat.parent.name))
    return out


def _as_from_a_shell() -> None:
    """In the child before exec: the signal state a shell gives a command (no signal blocked, SIGINT
    and SIGTERM at their defaults), not whatever an earlier test left in this worker."""
    signal.pthread_sigmask(signal.SIG_SETMASK, set())
    for s in (signal.SIGINT, signal.SIGTERM):
        signal.signal(s, signal.SIG_DFL)


def _wait_for(condition: Callable[[], bool], timeout_s: float) -> bool:
    """Poll ``condition`` until it holds or ``timeout_s`` has passed; whether it held."""
    deadline = time.monotonic() + timeout_s
    while not condition():
        if time.monotonic() > deadline:
            return False
        time.sleep(0.05)
    return True


@pytest.mark.slow
def test_terminated_run_keeps_previous_report_and_stops(tmp_path: Path) -> None:
    """SIGTERM mid-run exits 130, removes the staging folder, keeps the old report and leaves no process."""
    (tmp_path / "report.html").write_text("previous")
    argv = ["check", "--fast", "--jobs", "2", "--out", str(tmp_path), "--only", "SIM-NO-COLLISION-*"]
    proc = subprocess.Popen(
        [sys.executable, "-m", "proofs.cli", *argv],
        start_new_session=True,
        preexec_fn=_as_from_a_shell,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        # Under way: the staging folder exists and the run, two lanes and a campaign are alive.
        assert _wait_for(lambda: any(p.name.startswith(".navproof-staging-") for p in tmp_path.iterdir()), 120)
        assert _wait_for(lambda: len(_live(proc.pid)) >= 4, 120)
        proc.send_signal(signal.SIGTERM)
        _, err = proc.communicate(timeout=120)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
    assert proc.returncode == 130 and "Traceback" not in err
    assert _wait_for(lambda: not _live(proc.pid), 30) and [p.name for p in tmp_path.iterdir()] == ["report.html"]
    assert (tmp_path / "report.html").read_text() == "previous"


def _accept_file(tmp_path: Path, id_: str) -> Path:
    f = tmp_path / "accept.toml"
    f.write_text(
        f'format_version = 2\n[[accept]]\nid = "{id_}"\nvariant = "corrected"\nsonar = "ray"\n'
        'failure = "deadlock"\ndeadlock = "no_progress"\nreason = "r"\n'
    )
    return f


def test_accepting_a_sup_property_is_exit_2(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    """An acceptance naming a SUP-* (smt) property is refused with one line and exit 2."""
    assert main(["check", "--fast", "--out", str(tmp_path / "r"), "--accept", str(_accept_file(tmp_path, "SUP-MIRROR"))]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "cannot be accepted" in err[0]


def test_accepting_an_unknown_id_is_exit_2(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    """A misspelt acceptance id is an error naming it, not an acceptance that did not apply."""
    assert (
        main(["check", "--fast", "--out", str(tmp_path / "r"), "--accept", str(_accept_file(tmp_path, "SIM-NO-DEADLOK-RAY"))])
        == 2
    )
    assert "SIM-NO-DEADLOK-RAY" in capsys.readouterr().err


def test_results_json_records_the_overall_verdict(real_run: tuple[Evidence, Path]) -> None:
    """results.json carries the same overall verdict and exit code the run returned."""
    ev, out = real_run
    doc = json.loads((out / "results.json").read_text())
    assert (doc["judgement"]["overall"]["verdict"], doc["judgement"]["overall"]["exit_code"]) == (
        ev.judgement.overall.verdict.value,
        ev.exit_code,
    )


@pytest.mark.slow
@pytest.mark.parametrize(
    ("argv", "processes", "presses"),
    [
        (["check", "--fast", "--jobs", "2", "--only", "SIM-NO-COLLISION-*"], 4, 1),
        (["check", "--fast", "--jobs", "2", "--only", "SIM-NO-COLLISION-*"], 4, 2),
        (["fuzz", "--examples", "500", "--only", "SIM-NO-COLLISION-RAY"], 3, 1),
    ],
)
def test_ctrl_c_stops_quietly(tmp_path: Path, argv: list[str], processes: int, presses: int) -> None:
    """Ctrl-C (SIGINT to the whole process group, once or twice) mid-run exits 130 with no traceback and leaves no process."""
    out = ["--out", str(tmp_path / "r")] if argv[0] == "check" else ["--save", str(tmp_path / "s")]
    proc = subprocess.Popen(
        [sys.executable, "-m", "proofs.cli", *argv, *out],
        start_new_session=True,
        preexec_fn=_as_from_a_shell,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        # Under way: the main process, its lane(s) and a check process are alive.
        assert _wait_for(lambda: len(_live(proc.pid)) >= processes, 120)
        for _ in range(presses):
            os.killpg(proc.pid, signal.SIGINT)
        _, err = proc.communicate(timeout=120)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
    assert proc.returncode == 130 and "Traceback" not in err, err
    assert _wait_for(lambda: not _live(proc.pid), 30)
