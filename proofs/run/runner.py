"""Run obligations under a time budget each, on one or more worker lanes, into Results.

Each check runs in a forked child process, so a check that overruns its budget (a sympy
simplification that never returns, a solver that ignores its limit) is killed and reported
``unknown`` with the time spent, and a crash is reported ``error``; the run itself goes on.
Checks keep their budgets in work, not wall time (z3's resource units, CPU seconds), so the kill
is only a backstop: ``WALL_FACTOR`` times the budget, as for a z3 check (proofs.smt.budget).

The checks run on ``jobs`` lanes: forked processes that claim the next obligation from a shared
counter (``jobs=1`` is the serial run). Lanes are forked from the single-threaded main process,
never from a thread, so no lock can be inherited held. A display, if given, is told in the main
process when each obligation starts, how far a check that reports progress has got, and how it
ended. Results come back in obligation order whatever the lanes' timing.
"""

from __future__ import annotations

import multiprocessing as mp
import os
import signal
import time
import traceback
from collections.abc import Callable, Sequence
from functools import partial
from multiprocessing.connection import Connection, wait
from multiprocessing.sharedctypes import Synchronized
from typing import Protocol

from proofs.obligation import Obligation, Outcome
from proofs.results import SEARCH_KINDS, Result, Verdict
from proofs.smt.budget import WALL_FACTOR

#: A budget in seconds for each obligation.
BudgetOf = Callable[[Obligation], float]

#: Extra wall time a check process gets past its budget before it is killed (startup, teardown).
GRACE_S = 2.0

#: Longest wait of the main process between two ``Display.tick`` calls.
TICK_S = 1.0

#: The signals that stop a run: Ctrl-C and termination.
_STOP_SIGNALS = {signal.SIGINT, signal.SIGTERM}


class Display(Protocol):
    """What the runner tells about a run as it goes, always in the main process."""

    def started(self, ob: Obligation) -> None:
        """``ob`` was claimed by a lane and its check is starting."""

    def advanced(self, ob: Obligation, done: int, total: int) -> None:
        """The check of ``ob`` reported ``done`` of ``total`` steps (examples of a campaign)."""

    def finished(self, ob: Obligation, result: Result) -> None:
        """``ob`` ended with ``result``."""

    def tick(self) -> None:
        """About a second passed (whether or not anything else happened)."""


class _Silent:
    def started(self, ob: Obligation) -> None:
        pass

    def advanced(self, ob: Obligation, done: int, total: int) -> None:
        pass

    def finished(self, ob: Obligation, result: Result) -> None:
        pass

    def tick(self) -> None:
        pass


#: In a check process: the pipe to the runner waiting on it (None anywhere else).
_to_runner: Connection | None = None
#: In a lane: its pipe to the main process, which the lane's check processes must not hold open.
_to_main: Connection | None = None


def report_progress(done: int, total: int) -> None:
    """Called by a running check to say it has done ``done`` of ``total`` steps; does nothing when
    the check is not running under the runner."""
    if _to_runner is not None:
        _answer(_to_runner, ("progress", done, total))


def _answer(conn: Connection, msg: tuple[object, ...]) -> None:
    try:
        conn.send(msg)
    except OSError:  # the runner is gone (its lane was killed): nobody is left to tell
        pass


def _child(ob: Obligation, budget_s: float, conn: Connection) -> None:
    global _to_runner
    if _to_main is not None:
        # Else a killed lane's pipe stays open in its check, and the main process would not see
        # the lane die until the check ends.
        _to_main.close()
    _to_runner = conn
    try:
        outcome = ob.check(budget_s)
        assert isinstance(outcome, Outcome), type(outcome)
        _answer(conn, ("ok", outcome))
    except BaseException as exc:
        tb = traceback.format_exc(limit=4).strip().splitlines()
        _answer(conn, ("error", f"{type(exc).__name__}: {exc} [{tb[-3].strip() if len(tb) > 2 else ''}]"))
    finally:
        _to_runner = None
        conn.close()


def run_one(ob: Obligation, budget_s: float, advanced: Callable[[int, int], None] | None = None) -> Result:
    """Run one obligation's check in a child process and wrap the outcome in a Result;
    ``advanced(done, total)`` hears the check's progress reports."""
    t0 = time.perf_counter()
    ctx = mp.get_context("fork")
    recv, send = ctx.Pipe(duplex=False)
    proc = ctx.Process(target=_child, args=(ob, budget_s, send), daemon=True)
    proc.start()
    send.close()
    deadline = t0 + WALL_FACTOR * budget_s + GRACE_S
    msg: tuple[object, ...] | None = None
    while msg is None:
        left = deadline - time.perf_counter()
        if left <= 0:
            break
        if recv.poll(min(left, 0.5)):
            try:
                got = recv.recv()
            except EOFError:
                break
            if got[0] == "progress":
                if advanced is not None:
                    advanced(got[1], got[2])
            else:
                msg = got
        elif not proc.is_alive() and not recv.poll(0):
            break
    elapsed = time.perf_counter() - t0
    if proc.is_alive():
        proc.kill()
    proc.join(1.0)
    recv.close()
    if msg is None:
        if elapsed >= budget_s:
            outcome = Outcome(
                Verdict.unknown,
                message=f"timeout: killed after {elapsed:.2f} s of wall time (budget {budget_s:g} s, backstop {WALL_FACTOR:g} x)",
            )
        else:
            outcome = Outcome(Verdict.error, message=f"check process died (exit code {proc.exitcode})")
    elif msg[0] == "error":
        outcome = Outcome(Verdict.error, message=str(msg[1]))
    else:
        assert isinstance(msg[1], Outcome), type(msg[1])
        outcome = msg[1]
    return outcome_result(ob, outcome, elapsed)


def outcome_result(ob: Obligation, outcome: Outcome, seconds: float) -> Result:
    """The Result of ``ob`` from its check's outcome; a refutation without a witness, or a search
    that claims a proof, is a toolkit error."""
    verdict, witness, message = outcome.verdict, outcome.witness, outcome.message
    if verdict is Verdict.refuted and witness is None:
        verdict, message = Verdict.error, "refuted without a witness: a toolkit bug"
    elif ob.kind in SEARCH_KINDS and verdict is Verdict.proved:
        verdict, witness, message = Verdict.error, None, "a search claimed a proof: a toolkit bug"
    return Result(ob.id, ob.kind, ob.variant, ob.role, verdict, seconds, ob.statement, witness, message, outcome.details)


def _lost(ob: Obligation, why: str) -> Result:
    return Result(ob.id, ob.kind, ob.variant, ob.role, Verdict.error, 0.0, ob.statement, None, why)


def _stop(*_: object) -> None:
    """SIGTERM in a lane (or in a check it forked): kill the processes it started, then leave at once."""
    for proc in mp.active_children():
        proc.kill()
    os._exit(143)


def _tell(conn: Connection, i: int, done: int, total: int) -> None:
    conn.send(("progress", i, done, total))


def _lane(obligations: Sequence[Obligation], budget_of: BudgetOf, counter: Synchronized[int], conn: Connection) -> None:
    global _to_main
    _to_main = conn
    # A check may swallow SystemExit (hypothesis runs user code), so a stop must not rely on
    # exceptions: the handler, inherited by the lane's check processes too, kills and exits.
    signal.signal(signal.SIGTERM, _stop)
    # Ctrl-C reaches the whole process group; the main process alone answers it (by stopping
    # the lanes), so that no lane or check prints a traceback.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    # Blocked since the fork (see run); a stop that came meanwhile is delivered now, to _stop.
    signal.pthread_sigmask(signal.SIG_UNBLOCK, _STOP_SIGNALS)
    try:
        while True:
            with counter.get_lock():
                i = counter.value
                counter.value += 1
            if i >= len(obligations):
                return
            conn.send(("start", i))
            result = run_one(obligations[i], budget_of(obligations[i]), partial(_tell, conn, i))
            conn.send(("done", i, result))
    finally:
        conn.close()


def run(obligations: Sequence[Obligation], budget_of: BudgetOf, jobs: int = 1, display: Display | None = None) -> list[Result]:
    """Run every obligation on up to ``jobs`` lanes, each under its budget; see the module docstring."""
    assert jobs >= 1, jobs
    show: Display = display if display is not None else _Silent()
    results: list[Result | None] = [None] * len(obligations)
    ctx = mp.get_context("fork")
    counter = ctx.Value("i", 0)
    lanes: dict[Connection, tuple[mp.process.BaseProcess, list[int]]] = {}

    def start_lane() -> None:
        recv, send = ctx.Pipe(duplex=False)
        # Not daemonic: a lane forks the check processes, which daemons may not.
        proc = ctx.Process(target=_lane, args=(obligations, budget_of, counter, send))
        # A lane must never run this process's handlers (the CLI's raise KeyboardInterrupt, a
        # traceback in a lane), so it starts with the stop signals blocked until its own are set.
        # Blocked here too until the lane is registered, so that a stop cannot leave it unstopped.
        mask = signal.pthread_sigmask(signal.SIG_BLOCK, _STOP_SIGNALS)
        try:
            proc.start()
            lanes[recv] = (proc, [])
        finally:
            signal.pthread_sigmask(signal.SIG_SETMASK, mask)
        send.close()

    try:
        for _ in range(min(jobs, len(obligations))):
            start_lane()
        last_tick = time.monotonic()
        while lanes:
            ready = wait(list(lanes), timeout=TICK_S)
            if time.monotonic() - last_tick >= TICK_S:
                last_tick = time.monotonic()
                show.tick()
            for conn in ready:
                assert isinstance(conn, Connection)
                proc, current = lanes[conn]
                try:
                    msg = conn.recv()
                except EOFError:
                    proc.join()
                    del lanes[conn]
                    for i in current:
                        lost = _lost(obligations[i], f"worker lane died (exit code {proc.exitcode})")
                        results[i] = lost
                        show.finished(obligations[i], lost)
                    if current and counter.value < len(obligations):
                        start_lane()  # the lost obligation was used up, so a new lane makes progress
                    continue
                if msg[0] == "start":
                    current.append(msg[1])
                    show.started(obligations[msg[1]])
                elif msg[0] == "progress":
                    show.advanced(obligations[msg[1]], msg[2], msg[3])
                else:
                    current.remove(msg[1])
                    results[msg[1]] = msg[2]
                    show.finished(obligations[msg[1]], msg[2])
    finally:
        # A second Ctrl-C while the lanes are stopped must not cut the stop short and leave lanes
        # running: the stop signals wait until every lane is told and joined, then are delivered.
        mask = signal.pthread_sigmask(signal.SIG_BLOCK, _STOP_SIGNALS)
        try:
            for proc, _ in lanes.values():
                if proc.is_alive():
                    proc.terminate()
            for proc, _ in lanes.values():
                proc.join(5.0)
                if proc.is_alive():
                    proc.kill()
                    proc.join(1.0)
        finally:
            signal.pthread_sigmask(signal.SIG_SETMASK, mask)
    return [r if r is not None else _lost(ob, "not run: its worker lane died first") for ob, r in zip(obligations, results)]
