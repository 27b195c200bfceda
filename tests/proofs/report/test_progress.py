"""The progress display: plain lines off a terminal or with NO_COLOR, a status line on one."""

from __future__ import annotations

import io

import pytest

from proofs.obligation import Obligation, Outcome
from proofs.render.progress import Progress, clock, is_rich
from proofs.results import Verdict
from tests.proofs.report.conftest import result

OB = Obligation("SUP-TOTAL", "smt", "total", "requirement", "corrected", lambda b: Outcome(Verdict.proved), stage="smt")


class _Tty(io.StringIO):
    def isatty(self) -> bool:
        return True


def _show(stream: io.StringIO) -> str:
    p = Progress(stream, 1)
    p.started(OB)
    p.finished(OB, result("SUP-TOTAL"))
    p.close()
    return stream.getvalue()


def test_plain_lines_off_a_terminal() -> None:
    """Off a terminal the output is stage and result lines without escape codes."""
    out = _show(io.StringIO())
    assert "\x1b" not in out and "== smt" in out and "SUP-TOTAL (corrected): proved" in out


def test_no_color_gives_plain_lines_on_a_terminal(monkeypatch: pytest.MonkeyPatch) -> None:
    """NO_COLOR turns the terminal display into plain lines."""
    monkeypatch.setenv("NO_COLOR", "1")
    assert not is_rich(_Tty()) and "\x1b" not in _show(_Tty())


def test_terminal_gets_status_line(monkeypatch: pytest.MonkeyPatch) -> None:
    """On a terminal the running obligation is drawn as a status line and cleared again."""
    monkeypatch.delenv("NO_COLOR", raising=False)
    monkeypatch.setenv("TERM", "xterm")
    out = _show(_Tty())
    assert "\r\x1b[K" in out and "[0/1" in out


def test_clock_format() -> None:
    """Elapsed time reads m:ss below an hour and h:mm:ss above."""
    assert (clock(5), clock(125), clock(3725)) == ("0:05", "2:05", "1:02:05")


def test_plain_heartbeat_names_what_is_still_running(monkeypatch: pytest.MonkeyPatch) -> None:
    """Off a terminal, a tick after a quiet minute prints which obligations are still running."""
    import proofs.render.progress

    monkeypatch.setattr(proofs.render.progress, "HEARTBEAT_S", 0.0)
    stream = io.StringIO()
    p = Progress(stream, 1)
    p.started(OB)
    p.tick()
    assert "still running: SUP-TOTAL (corrected)" in stream.getvalue()
