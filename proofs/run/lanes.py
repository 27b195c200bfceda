"""Run obligations on parallel worker lanes, so a run uses every core it is given.

Each lane is a forked process that claims the next obligation from a shared counter and runs it
through ``proofs.run.runner.run_one`` (which forks once more, so budgets and crash isolation are the
runner's). Lanes are forked from the single-threaded main process, never from a thread, so no
lock can be inherited held. Results come back in obligation order whatever the lanes' timing.
"""

from __future__ import annotations

import multiprocessing as mp
import os
import signal
from collections.abc import Callable, Sequence
from multiprocessing.connection import Connection, wait

from proofs.obligation import Obligation
from proofs.results import Result, Verdict
from proofs.run.runner import run_one

Budget = Callable[[Obligation], float]
Started = Callable[[Obligation], None]
Finished = Callable[[Obligation, Result], None]


def _stop(*_: object) -> None:
    """SIGTERM in a lane (or in a check it forked): kill the processes it started, then leave at once."""
    for proc in mp.active_children():
        proc.kill()
    os._exit(143)


def _lane(obligations: Sequence[Obligation], budget: Budget, counter, conn: Connection) -> None:
    # A check may swallow SystemExit (hypothesis runs user code), so a stop must not rely on
    # exceptions: the handler, inherited by the lane's check processes too, kills and exits.
    signal.signal(signal.SIGTERM, _stop)
    try:
        while True:
            with counter.get_lock():
                i = counter.value
                counter.value += 1
            if i >= len(obligations):
                return
            conn.send(("start", i))
            conn.send(("done", i, run_one(obligations[i], budget(obligations[i]))))
    finally:
        conn.close()


def _lost(ob: Obligation, why: str) -> Result:
    return Result(ob.id, ob.kind, ob.variant, ob.role, Verdict.error, 0.0, ob.statement, None, why)


def run_lanes(
    obligations: Sequence[Obligation],
    budget: Budget,
    jobs: int,
    started: Started,
    finished: Finished,
    tick: Callable[[], None] | None = None,
) -> list[Result]:
    """Run every obligation on up to ``jobs`` lanes; ``started``/``finished`` (and ``tick``, about
    once a second while lanes work) are called in this process."""
    results: list[Result | None] = [None] * len(obligations)
    jobs = min(jobs, len(obligations))
    if jobs > 1:
        _run_parallel(obligations, budget, jobs, started, finished, results, tick or (lambda: None))
    for i, ob in enumerate(obligations):
        if results[i] is None:  # sequential run, or left over by a lane that died
            started(ob)
            results[i] = run_one(ob, budget(ob))
            finished(ob, results[i])
    return [r for r in results if r is not None]


def _run_parallel(
    obligations: Sequence[Obligation],
    budget: Budget,
    jobs: int,
    started: Started,
    finished: Finished,
    results: list[Result | None],
    tick: Callable[[], None],
) -> None:
    ctx = mp.get_context("fork")
    counter = ctx.Value("i", 0)
    lanes: dict[Connection, tuple[mp.process.BaseProcess, list[int]]] = {}
    try:
        for _ in range(jobs):
            recv, send = ctx.Pipe(duplex=False)
            # Not daemonic: a lane forks the runner's check processes, which daemons may not.
            proc = ctx.Process(target=_lane, args=(obligations, budget, counter, send))
            proc.start()
            send.close()
            lanes[recv] = (proc, [])
        while lanes:
            ready = wait(list(lanes), timeout=1.0)
            if not ready:
                tick()
            for conn in ready:
                proc, current = lanes[conn]
                try:
                    msg = conn.recv()
                except EOFError:
                    proc.join()
                    for i in current:
                        results[i] = _lost(obligations[i], f"worker lane died (exit code {proc.exitcode})")
                        finished(obligations[i], results[i])
                    del lanes[conn]
                    continue
                if msg[0] == "start":
                    current.append(msg[1])
                    started(obligations[msg[1]])
                else:
                    current.remove(msg[1])
                    results[msg[1]] = msg[2]
                    finished(obligations[msg[1]], msg[2])
    finally:
        for proc, _ in lanes.values():
            if proc.is_alive():
                proc.terminate()
            proc.join(5.0)
