"""The progress display of a long run: stage, obligation and elapsed time.

On a terminal it keeps one status line (what is running, how far, how long) above which each
finished obligation is printed with a coloured verdict; when the stream is not a terminal, or
NO_COLOR is set, or TERM is dumb, it prints plain lines only, one per stage and per result, so
CI logs stay readable.
"""

from __future__ import annotations

import os
import shutil
import time
from typing import TextIO

from proofs.obligation import Obligation
from proofs.results import Result, Verdict

#: Seconds without output after which a plain display says what is still running.
HEARTBEAT_S = 60.0

_COLOURS = {Verdict.proved: "32", Verdict.not_refuted: "36", Verdict.refuted: "31", Verdict.unknown: "33", Verdict.error: "35"}


def is_rich(stream: TextIO) -> bool:
    """Whether ``stream`` is a terminal that may get colour and a redrawn status line."""
    if os.environ.get("NO_COLOR") or os.environ.get("TERM") == "dumb":
        return False
    try:
        return stream.isatty()
    except (AttributeError, ValueError):
        return False


def clock(seconds: float) -> str:
    """Elapsed time as m:ss (or h:mm:ss)."""
    s = int(seconds)
    return f"{s // 3600}:{s // 60 % 60:02d}:{s % 60:02d}" if s >= 3600 else f"{s // 60}:{s % 60:02d}"


def stage_of(ob: Obligation) -> str:
    """The stage an obligation belongs to: its own ``stage`` or else its kind."""
    return ob.stage or ob.kind


class Progress:
    """Tells a person what a run is doing; the runner calls ``started`` and ``finished``."""

    def __init__(self, stream: TextIO, total: int, rich: bool | None = None) -> None:
        self._out = stream
        self._total = total
        self._rich = is_rich(stream) if rich is None else rich
        self._t0 = time.monotonic()
        self._done = 0
        self._running: dict[int, Obligation] = {}
        self._stages: set[str] = set()
        self._status = False
        self._last_line = self._t0

    def _elapsed(self) -> str:
        return clock(time.monotonic() - self._t0)

    def _clear(self) -> None:
        if self._status:
            self._out.write("\r\x1b[K")
            self._status = False

    def _draw(self) -> None:
        if not self._rich:
            return
        self._clear()
        names = ", ".join(f"{stage_of(ob)}: {ob.id} ({ob.variant or 'paper'})" for ob in self._running.values())
        line = f"[{self._done}/{self._total} {self._elapsed()}] {names}"
        width = max(20, _columns() - 1)
        self._out.write("\x1b[2m" + line[:width] + "\x1b[0m")
        self._status = True
        self._out.flush()

    def _line(self, text: str) -> None:
        self._last_line = time.monotonic()
        self._clear()
        self._out.write(text + "\n")
        self._out.flush()

    def message(self, text: str) -> None:
        """A free line such as 'writing report to reports/'."""
        self._line(f"[{self._elapsed()}] {text}")
        self._draw()

    def started(self, ob: Obligation) -> None:
        """An obligation began; a stage's first obligation also announces the stage."""
        stage = stage_of(ob)
        if stage not in self._stages:
            self._stages.add(stage)
            header = f"== {stage}"
            self._line(f"\x1b[1m{header}\x1b[0m" if self._rich else header)
        self._running[id(ob)] = ob
        self._draw()

    def finished(self, ob: Obligation, result: Result) -> None:
        """An obligation ended with ``result``."""
        self._running.pop(id(ob), None)
        self._done += 1
        verdict = result.verdict.value
        if self._rich:
            verdict = f"\x1b[{_COLOURS[result.verdict]}m{verdict}\x1b[0m"
        width = len(str(self._total))
        self._line(
            f"[{self._done:>{width}}/{self._total} {self._elapsed():>5}] {stage_of(ob):<8} "
            f"{ob.id} ({ob.variant or 'paper'}): {verdict} in {result.seconds:.2f}s"
        )
        self._draw()

    def tick(self) -> None:
        """Time passed with nothing finishing: redraw the status line, or every minute a plain line."""
        if self._rich:
            self._draw()
            return
        now = time.monotonic()
        if self._running and now - self._last_line >= HEARTBEAT_S:
            names = ", ".join(f"{ob.id} ({ob.variant or 'paper'})" for ob in self._running.values())
            self._line(f"[{self._done}/{self._total} {self._elapsed():>5}] still running: {names}")

    def close(self) -> None:
        """Remove the status line."""
        self._clear()
        self._out.flush()


def _columns() -> int:
    # A pseudo-terminal may report zero columns; shutil falls back to a sane width then.
    return shutil.get_terminal_size((100, 24)).columns or 100
