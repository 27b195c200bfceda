"""The progress display of a run (every command's): what runs, how far, how long, each verdict.

On an interactive terminal a live status (the run's bar, and one line per running obligation
with a campaign's example count) sits below the finished obligations. Off a terminal, or on a
dumb one, it prints plain lines only, one per stage and per result and, after a quiet
``HEARTBEAT_S``, what is still running, so CI logs stay readable. Colour is rich's: NO_COLOR
removes it, FORCE_COLOR forces it even off a terminal (where lines stay plain: colour does not
make a log a terminal).
"""

from __future__ import annotations

import time
from types import TracebackType
from typing import TextIO

from rich.console import Console
from rich.progress import BarColumn, TaskID, TextColumn, TimeElapsedColumn
from rich.progress import Progress as LiveBars
from rich.text import Text

from proofs.obligation import Obligation
from proofs.results import Result, Verdict

#: Seconds without output after which a plain display says what is still running.
HEARTBEAT_S = 60.0

_STYLES = {
    Verdict.proved: "green",
    Verdict.not_refuted: "cyan",
    Verdict.refuted: "red",
    Verdict.unknown: "yellow",
    Verdict.error: "magenta",
    Verdict.killed: "green",
    Verdict.survived: "red",
    Verdict.equivalent: "cyan",
}


def clock(seconds: float) -> str:
    """Elapsed time as m:ss (or h:mm:ss)."""
    s = int(seconds)
    return f"{s // 3600}:{s // 60 % 60:02d}:{s % 60:02d}" if s >= 3600 else f"{s // 60}:{s % 60:02d}"


def stage_of(ob: Obligation) -> str:
    """The stage an obligation belongs to: its own ``stage`` or else its kind."""
    return ob.stage or ob.kind


def _name(ob: Obligation) -> str:
    return f"{ob.id} ({ob.variant or 'paper'})"


def _isatty(stream: TextIO) -> bool:
    try:
        return stream.isatty()
    except (AttributeError, ValueError):  # no such method, or a closed stream
        return False


class Progress:
    """Tells a person what a run is doing: the runner's ``Display``, plus free messages.

    A context manager: leaving it removes the live status (and gives the cursor back) however
    the run ends.
    """

    def __init__(self, stream: TextIO, total: int) -> None:
        self._console = Console(file=stream, highlight=False, markup=False, emoji=False, soft_wrap=True)
        self._total = total
        self._t0 = time.monotonic()
        self._last_line = self._t0
        self._done = 0
        self._running: dict[int, tuple[Obligation, str]] = {}  # by id(ob): the obligation, its count
        self._stages: set[str] = set()
        self._bars: LiveBars | None = None
        self._tasks: dict[int, TaskID] = {}
        if self._console.is_interactive and _isatty(stream):
            self._bars = LiveBars(
                TextColumn("{task.description}"),
                BarColumn(bar_width=24),
                TextColumn("{task.fields[count]}"),
                TimeElapsedColumn(),
                console=self._console,
                # No refresh thread: the runner forks lanes from this process, which must stay
                # single-threaded; tick() redraws instead.
                auto_refresh=False,
                transient=True,
                redirect_stdout=False,
                redirect_stderr=False,
            )
            self._overall = self._bars.add_task("all obligations", total=total, count=f"0/{total}")
            self._bars.start()

    @property
    def live(self) -> bool:
        """Whether a live status is drawn (an interactive terminal) rather than plain lines."""
        return self._bars is not None

    def __enter__(self) -> Progress:
        return self

    def __exit__(self, kind: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None) -> None:
        self.close()

    def _elapsed(self) -> str:
        return clock(time.monotonic() - self._t0)

    def _line(self, text: Text) -> None:
        self._last_line = time.monotonic()
        self._console.print(text)
        self._refresh()

    def _refresh(self) -> None:
        if self._bars is not None:
            self._bars.refresh()

    def message(self, text: str) -> None:
        """A free line such as 'writing the report to reports/'."""
        self._line(Text(f"[{self._elapsed()}] {text}"))

    def started(self, ob: Obligation) -> None:
        """An obligation began; a stage's first obligation also announces the stage."""
        stage = stage_of(ob)
        if stage not in self._stages:
            self._stages.add(stage)
            self._line(Text(f"== {stage}", style="bold"))
        self._running[id(ob)] = (ob, "")
        if self._bars is not None:
            self._tasks[id(ob)] = self._bars.add_task(f"  {stage:<8} {_name(ob)}", total=None, count="")
        self._refresh()

    def advanced(self, ob: Obligation, done: int, total: int) -> None:
        """The check of ``ob`` has done ``done`` of ``total`` steps (a campaign's examples)."""
        count = f"{done}/{total}"
        self._running[id(ob)] = (ob, count)
        if self._bars is not None and id(ob) in self._tasks:
            self._bars.update(self._tasks[id(ob)], completed=done, total=total, count=count)
            self._refresh()

    def finished(self, ob: Obligation, result: Result) -> None:
        """An obligation ended with ``result``."""
        self._running.pop(id(ob), None)
        self._done += 1
        if self._bars is not None:
            if id(ob) in self._tasks:
                self._bars.remove_task(self._tasks.pop(id(ob)))
            self._bars.update(self._overall, completed=self._done, count=f"{self._done}/{self._total}")
        width = len(str(self._total))
        self._line(
            Text.assemble(
                f"[{self._done:>{width}}/{self._total} {self._elapsed():>5}] {stage_of(ob):<8} {_name(ob)}: ",
                (result.verdict.value, _STYLES[result.verdict]),
                f" in {result.seconds:.2f}s",
            )
        )

    def tick(self) -> None:
        """Time passed: redraw the live status, or after a quiet ``HEARTBEAT_S`` say what still runs."""
        if self._bars is not None:
            self._refresh()
            return
        if self._running and time.monotonic() - self._last_line >= HEARTBEAT_S:
            names = ", ".join(f"{_name(ob)}{f' {count}' if count else ''}" for ob, count in self._running.values())
            self._line(Text(f"[{self._done}/{self._total} {self._elapsed():>5}] still running: {names}"))

    def close(self) -> None:
        """Remove the live status; the printed lines stay."""
        if self._bars is not None:
            self._bars.stop()
            self._bars = None
