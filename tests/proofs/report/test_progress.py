"""The progress display: plain lines off a terminal or on a dumb one, a live status on a terminal,
colour as NO_COLOR and FORCE_COLOR say."""

from __future__ import annotations

import io
import re

import pytest

from proofs.obligation import Obligation, Outcome
from proofs.render.progress import Progress, clock
from proofs.results import Verdict
from tests.proofs.report.conftest import result

OB = Obligation("SUP-TOTAL", "smt", "total", "requirement", "corrected", lambda b: Outcome(Verdict.proved), stage="smt")

#: An SGR sequence that sets a foreground colour (30-37, 38;..., 90-97).
_COLOUR = re.compile(r"\x1b\[(?:[0-9;]*;)?(?:3[0-8]|9[0-7])[;m]")
#: rich's live display hides the cursor while it draws.
_HIDE_CURSOR = "\x1b[?25l"


class _Tty(io.StringIO):
    def isatty(self) -> bool:
        return True


@pytest.fixture(autouse=True)
def _plain_environment(monkeypatch: pytest.MonkeyPatch) -> None:
    """Each test sets the variables it is about; the rest are as on a plain xterm."""
    for name in ("NO_COLOR", "FORCE_COLOR", "TTY_COMPATIBLE", "TTY_INTERACTIVE", "COLUMNS"):
        monkeypatch.delenv(name, raising=False)
    monkeypatch.setenv("TERM", "xterm")


def _show(stream: io.StringIO) -> str:
    with Progress(stream, 1) as p:
        p.started(OB)
        p.advanced(OB, 3, 50)
        p.finished(OB, result("SUP-TOTAL"))
    return stream.getvalue()


def test_plain_lines_off_a_terminal() -> None:
    """Off a terminal the output is stage and result lines without escape codes."""
    out = _show(io.StringIO())
    assert "\x1b" not in out and out.splitlines() == ["== smt", "[1/1  0:00] smt      SUP-TOTAL (corrected): proved in 0.50s"]


def test_dumb_terminal_gets_plain_lines(monkeypatch: pytest.MonkeyPatch) -> None:
    """On a terminal with TERM=dumb the output is the same plain lines."""
    monkeypatch.setenv("TERM", "dumb")
    assert _show(_Tty()) == _show(io.StringIO())


def test_terminal_gets_a_live_status() -> None:
    """On a terminal a live status shows the running obligation with its example count."""
    out = _show(_Tty())
    assert _HIDE_CURSOR in out and "SUP-TOTAL (corrected)" in out and "3/50" in out


def test_terminal_colours_the_verdict() -> None:
    """On a terminal the verdict is coloured."""
    assert _COLOUR.search(_show(_Tty()))


def test_no_color_removes_colour_on_a_terminal(monkeypatch: pytest.MonkeyPatch) -> None:
    """NO_COLOR takes every colour out of the terminal display."""
    monkeypatch.setenv("NO_COLOR", "1")
    out = _show(_Tty())
    assert "proved" in out and not _COLOUR.search(out)


def test_force_color_colours_plain_lines(monkeypatch: pytest.MonkeyPatch) -> None:
    """FORCE_COLOR colours the verdict off a terminal, and the lines stay lines (no live status)."""
    monkeypatch.setenv("FORCE_COLOR", "1")
    out = _show(io.StringIO())
    assert _COLOUR.search(out) and _HIDE_CURSOR not in out


def test_clock_format() -> None:
    """Elapsed time reads m:ss below an hour and h:mm:ss above."""
    assert (clock(5), clock(125), clock(3725)) == ("0:05", "2:05", "1:02:05")


def test_plain_heartbeat_names_what_is_still_running(monkeypatch: pytest.MonkeyPatch) -> None:
    """Off a terminal, a tick after a quiet minute says what still runs and how far it is."""
    import proofs.render.progress

    monkeypatch.setattr(proofs.render.progress, "HEARTBEAT_S", 0.0)
    stream = io.StringIO()
    with Progress(stream, 1) as p:
        p.started(OB)
        p.advanced(OB, 3, 50)
        p.tick()
    assert "still running: SUP-TOTAL (corrected) 3/50" in stream.getvalue()


def test_live_status_is_removed_when_the_run_fails() -> None:
    """An exception inside the display's block still ends the live status and shows the cursor."""
    stream = _Tty()
    with pytest.raises(KeyboardInterrupt), Progress(stream, 1) as p:
        p.started(OB)
        raise KeyboardInterrupt
    assert stream.getvalue().count("\x1b[?25h") == 1
