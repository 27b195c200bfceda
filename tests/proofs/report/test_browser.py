"""report.html in headless Chromium: it renders, shows the verdict matrix and a plot, and makes no request.

Chromium runs with a fresh profile, its resolver mapping every host to nothing and a proxy on a
closed loopback port, so not even the browser's own background fetches can leave the machine;
its network log then shows whether the *page* asked for anything that is not a local file.
"""

from __future__ import annotations

import json
import os
import shutil
import struct
import subprocess
import zlib
from html.parser import HTMLParser
from pathlib import Path

import numpy as np
import pytest

# The browser reads the small real check's report; with test_check.py's tests of the same run
# these stay on one xdist worker (--dist loadgroup), so the run is made once.
pytestmark = [pytest.mark.slow, pytest.mark.xdist_group("real_run")]

CHROMIUM = "/usr/bin/chromium"
FLAGS = (
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--host-resolver-rules=MAP * ~NOTFOUND",
    "--proxy-server=127.0.0.1:9",
)
BADGE_GREEN, BADGE_RED = (0x1A, 0x7F, 0x37), (0xCF, 0x22, 0x2E)
PLOT_BLUE = (0x1F, 0x77, 0xB4)  # proofs.render.svg's first palette colour: paths and series, never the page's CSS


def _chromium() -> str:
    path = CHROMIUM if os.path.exists(CHROMIUM) else shutil.which("chromium")
    if path:
        return path
    if os.environ.get("CI") == "true":
        pytest.fail("chromium is not installed, and under CI the browser test must run (.ci/run installs it)")
    pytest.skip("chromium is not installed (apt-get install chromium); CI installs it and runs this test")


def _browse(tmp: Path, url: str, *extra: str) -> subprocess.CompletedProcess[str]:
    profile = tmp / f"profile-{len(list(tmp.iterdir()))}"
    return subprocess.run(
        [_chromium(), *FLAGS, f"--user-data-dir={profile}", *extra, url], capture_output=True, text=True, timeout=120, check=False
    )


def _framed(tmp: Path, url: str, anchor: str) -> str:
    """A page showing ``url`` scrolled to ``#anchor`` (headless screenshots ignore a top-level fragment)."""
    frame = tmp / f"frame-{anchor}.html"
    frame.write_text(
        '<!DOCTYPE html><html><body style="margin:0">'
        f'<iframe src="{url}#{anchor}" style="border:0;width:1400px;height:1000px"></iframe></body></html>'
    )
    return frame.as_uri()


def _screenshot(tmp: Path, url: str, name: str, netlog: Path | None = None) -> np.ndarray:
    png = tmp / f"{name}.png"
    extra = [f"--screenshot={png}", "--window-size=1400,1000"]
    if netlog is not None:
        extra.append(f"--log-net-log={netlog}")
    proc = _browse(tmp, url, *extra)
    assert png.exists(), proc.stderr[-2000:]
    return decode_png(png.read_bytes())


def decode_png(data: bytes) -> np.ndarray:
    """An (height, width, 3) uint8 array of an 8-bit RGB or RGBA PNG (what Chromium writes)."""
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    pos, idat, width, height, ch = 8, b"", 0, 0, 0
    while pos < len(data):
        (length,), kind = struct.unpack(">I", data[pos : pos + 4]), data[pos + 4 : pos + 8]
        body = data[pos + 8 : pos + 8 + length]
        if kind == b"IHDR":
            width, height, depth, colour = struct.unpack(">IIBB", body[:10])
            assert depth == 8 and colour in (2, 6), (depth, colour)
            ch = 3 if colour == 2 else 4
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    stride = width * ch
    raw = np.frombuffer(zlib.decompress(idat), dtype=np.uint8).reshape(height, stride + 1)
    out = np.zeros((height, stride), dtype=np.uint8)
    prev = np.zeros(stride, dtype=np.uint8)
    for y in range(height):
        f, line = raw[y, 0], raw[y, 1:]
        if f == 0:
            cur = line.copy()
        elif f == 1:  # Sub: a running sum per channel
            cur = (line.reshape(width, ch).astype(np.int64).cumsum(axis=0) % 256).astype(np.uint8).ravel()
        elif f == 2:  # Up
            cur = line + prev
        else:  # Average and Paeth depend on the reconstructed left byte: byte by byte
            cur_b, up = bytearray(line.tobytes()), prev.tobytes()
            for i in range(stride):
                a = cur_b[i - ch] if i >= ch else 0
                b = up[i]
                if f == 3:
                    cur_b[i] = (cur_b[i] + (a + b) // 2) & 255
                    continue
                c = up[i - ch] if i >= ch else 0
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                cur_b[i] = (cur_b[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
            cur = np.frombuffer(bytes(cur_b), dtype=np.uint8)
        out[y] = cur
        prev = cur
    return out.reshape(height, width, ch)[:, :, :3]


def _count(img: np.ndarray, colour: tuple[int, int, int], tol: int = 24) -> int:
    return int((np.abs(img.astype(np.int16) - np.array(colour, dtype=np.int16)) <= tol).all(axis=2).sum())


def _non_white(img: np.ndarray) -> float:
    return float((img.min(axis=2) < 235).mean())


def page_requests(netlog: Path) -> list[str]:
    """URLs that web content (not the browser itself) asked for, from a Chromium network log."""
    log = json.loads(netlog.read_text())
    start = log["constants"]["logEventTypes"]["URL_REQUEST_START_JOB"]
    out = []
    for e in log["events"]:
        p = e.get("params") or {}
        if e["type"] == start and "url" in p and p.get("initiator") != "not an origin":
            out.append(p["url"])
    return out


class _Dom(HTMLParser):
    def __init__(self) -> None:
        super().__init__()
        self.stack: list[str] = []
        self.in_matrix = 0
        self.matrix_badges = 0
        self.figures_svg = 0
        self.maths = 0
        self._section: list[str] = []

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        a = dict(attrs)
        if tag == "section":
            self._section.append(a.get("id") or "")
        if tag == "span" and "badge" in (a.get("class") or "") and "matrix" in self._section:
            self.matrix_badges += 1
        if tag == "svg" and self.stack and self.stack[-1] == "figure":
            self.figures_svg += 1
        if tag == "math":
            self.maths += 1
        self.stack.append(tag)

    def handle_endtag(self, tag: str) -> None:
        if tag == "section" and self._section:
            self._section.pop()
        while self.stack and self.stack.pop() != tag:
            pass


@pytest.fixture(scope="module")
def page(request: pytest.FixtureRequest) -> str:
    """The file:// URL of the small real run's report (skips before running it when there is no browser)."""
    _chromium()
    return (request.getfixturevalue("real_run")[1] / "report.html").resolve().as_uri()


def test_page_is_not_blank(page: str, tmp_path: Path) -> None:
    """The top of the page has a substantial share of non-white pixels."""
    assert _non_white(_screenshot(tmp_path, page, "top")) > 0.03


def test_verdict_matrix_is_visible(page: str, tmp_path: Path) -> None:
    """Scrolled to the matrix, the screenshot shows its coloured verdict badges."""
    rows = _screenshot(tmp_path, _framed(tmp_path, page, "matrix"), "matrix")
    assert _count(rows, BADGE_GREEN) + _count(rows, BADGE_RED) > 300


def test_a_plot_is_visible(page: str, tmp_path: Path) -> None:
    """Scrolled to the paper experiment's first figure, the screenshot shows plotted series."""
    html = Path(page.removeprefix("file://")).read_text()
    anchor = html.split('<figure id="fig-sim-paper-experiment', 1)[1].split('"', 1)[0]
    rows = _screenshot(tmp_path, _framed(tmp_path, page, "fig-sim-paper-experiment" + anchor), "experiment")
    assert _count(rows, PLOT_BLUE, tol=40) > 200


def test_dom_has_matrix_plots_and_math(page: str, tmp_path: Path) -> None:
    """The rendered DOM has verdict badges in the matrix, inline SVG figures and MathML."""
    proc = _browse(tmp_path, page, "--dump-dom")
    dom = _Dom()
    dom.feed(proc.stdout)
    assert dom.matrix_badges >= 3 and dom.figures_svg >= 1 and dom.maths >= 1


def test_page_makes_no_request(page: str, tmp_path: Path) -> None:
    """Loading the report asks for nothing but the file itself."""
    netlog = tmp_path / "net.json"
    _screenshot(tmp_path, page, "net", netlog)
    assert [u for u in page_requests(netlog) if not u.startswith("file:")] == []


def test_request_check_sees_a_leaking_page(tmp_path: Path) -> None:
    """The network-log check is not vacuous: a page with an external image is caught."""
    leak = tmp_path / "leak.html"
    leak.write_text('<!DOCTYPE html><p>leak</p><img src="http://example.invalid/x.png">')
    netlog = tmp_path / "net.json"
    _screenshot(tmp_path, leak.as_uri(), "leak", netlog)
    assert "http://example.invalid/x.png" in page_requests(netlog)
