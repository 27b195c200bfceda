"""Run obligations under a time budget each, turning every outcome into a Result.

Each check runs in a forked child process, so a check that overruns its budget (a sympy
simplification that never returns, a solver that ignores its timeout) is killed and reported
``unknown`` with the time spent, and a crash is reported ``error``; the run itself goes on.
"""

from __future__ import annotations

import multiprocessing as mp
import os
import time
import traceback
from collections.abc import Callable, Sequence
from multiprocessing.connection import Connection

from proofs.obligation import Obligation, Outcome
from proofs.results import Result, Verdict

Progress = Callable[[Obligation, int, int, Result | None], None]

#: Extra wall time a child gets past its budget before it is killed (startup, teardown).
GRACE_S = 2.0


def _child(ob: Obligation, budget_s: float, conn: Connection) -> None:
    try:
        outcome = ob.check(budget_s)
        assert isinstance(outcome, Outcome), type(outcome)
        conn.send(("ok", outcome))
    except BaseException as exc:
        tb = traceback.format_exc(limit=4).strip().splitlines()
        conn.send(("error", f"{type(exc).__name__}: {exc} [{tb[-3].strip() if len(tb) > 2 else ''}]"))
    finally:
        conn.close()


def run_one(ob: Obligation, budget_s: float, isolate: bool = True) -> Result:
    """Run one obligation's check and wrap the outcome in a Result."""
    t0 = time.perf_counter()
    if not isolate:
        try:
            outcome = ob.check(budget_s)
        except Exception as exc:
            outcome = Outcome(Verdict.error, message=f"{type(exc).__name__}: {exc}")
        return _result(ob, outcome, time.perf_counter() - t0)
    ctx = mp.get_context("fork")
    recv, send = ctx.Pipe(duplex=False)
    proc = ctx.Process(target=_child, args=(ob, budget_s, send), daemon=True)
    proc.start()
    send.close()
    deadline = t0 + budget_s + GRACE_S
    msg: tuple[str, object] | None = None
    while msg is None:
        left = deadline - time.perf_counter()
        if left <= 0:
            break
        if recv.poll(min(left, 0.5)):
            try:
                msg = recv.recv()
            except EOFError:
                break
        elif not proc.is_alive() and not recv.poll(0):
            break
    elapsed = time.perf_counter() - t0
    if proc.is_alive():
        proc.kill()
    proc.join(1.0)
    recv.close()
    if msg is None:
        if elapsed >= budget_s:
            outcome = Outcome(Verdict.unknown, message=f"timeout after {elapsed:.2f} s (budget {budget_s:g} s)")
        else:
            outcome = Outcome(Verdict.error, message=f"check process died (exit code {proc.exitcode})")
    elif msg[0] == "error":
        outcome = Outcome(Verdict.error, message=str(msg[1]))
    else:
        outcome = msg[1]  # type: ignore[assignment]
    return _result(ob, outcome, elapsed)


def _result(ob: Obligation, outcome: Outcome, seconds: float) -> Result:
    verdict = outcome.verdict
    if verdict is Verdict.refuted and outcome.witness is None:
        return Result(
            ob.id,
            ob.kind,
            ob.variant,
            ob.role,
            Verdict.error,
            seconds,
            ob.statement,
            None,
            "refuted without a witness: a toolkit bug",
            outcome.details,
        )
    if ob.kind in ("fuzz", "sim") and verdict is Verdict.proved:
        return Result(
            ob.id,
            ob.kind,
            ob.variant,
            ob.role,
            Verdict.error,
            seconds,
            ob.statement,
            None,
            "a search claimed a proof: a toolkit bug",
            outcome.details,
        )
    return Result(
        ob.id,
        ob.kind,
        ob.variant,
        ob.role,
        verdict,
        seconds,
        ob.statement,
        outcome.witness,
        outcome.message,
        outcome.details,
    )


def run_all(
    obligations: Sequence[Obligation], budget_s: float, progress: Progress | None = None, isolate: bool | None = None
) -> list[Result]:
    """Run every obligation in order; ``progress`` is told before (result None) and after each."""
    if isolate is None:
        isolate = os.environ.get("NAVPROOF_NO_FORK") != "1"
    out = []
    for i, ob in enumerate(obligations):
        if progress:
            progress(ob, i, len(obligations), None)
        r = run_one(ob, budget_s, isolate=isolate)
        out.append(r)
        if progress:
            progress(ob, i, len(obligations), r)
    return out
