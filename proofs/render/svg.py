"""Small dependency-free SVG plots: line plots over time and 2D world/trajectory plots.

An ``Axes`` collects marks in data coordinates (lines, points, circles, polygons, segments,
markers, text) and renders them with ticks, labels and a legend; ``figure`` lays several axes
out in a grid as one ``<svg>`` element that can be written to a file or inlined in HTML.
Non-finite values break a line (NaN gaps) and are skipped as points. No style sheet, no
scripts: every attribute is inline so that the output survives being pasted anywhere.

    ax = Axes(title="heading", xlabel="t [s]", ylabel="rad")
    ax.line(t, heading, label="theta")
    svg_text = figure([ax])
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from xml.sax.saxutils import escape

#: Data coordinate to pixel coordinate along one axis.
_Scale = Callable[[float], float]

PALETTE = ("#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f")

_MARGIN = (52, 14, 30, 42)  # left, right, top, bottom (px): room for tick labels and titles


def _f(x: float) -> str:
    """A pixel coordinate, short."""
    return f"{x:.1f}".rstrip("0").rstrip(".")


def _finite(x: object) -> bool:
    return isinstance(x, (int, float)) and math.isfinite(x)


def nice_ticks(lo: float, hi: float, target: int = 6) -> list[float]:
    """Round tick positions (1, 2, 5 x 10^k steps) covering [lo, hi]."""
    if not (math.isfinite(lo) and math.isfinite(hi)) or hi <= lo:
        return [lo] if math.isfinite(lo) else []
    raw = (hi - lo) / max(target, 1)
    mag = 10 ** math.floor(math.log10(raw))
    step = next(m * mag for m in (1, 2, 2.5, 5, 10) if m * mag >= raw)
    first = math.ceil(lo / step - 1e-9) * step
    out, k = [], 0
    while first + k * step <= hi + 1e-9 * step:
        out.append(round(first + k * step, 12))
        k += 1
    return out


def _tick_label(v: float) -> str:
    return f"{v:.6g}" if abs(v) >= 1e-9 else "0"


@dataclass
class _Mark:
    kind: str
    data: tuple
    style: dict[str, object]


@dataclass
class Axes:
    """One plot panel; add marks with the methods below, then render with ``figure``."""

    title: str = ""
    xlabel: str = ""
    ylabel: str = ""
    width_px: int = 520
    height_px: int = 260
    equal_aspect: bool = False  # one metre is the same length on both axes (world plots)
    xlim: tuple[float, float] | None = None
    ylim: tuple[float, float] | None = None
    legend: bool = True
    xticks: Sequence[tuple[float, str]] | None = None  # (position, label) instead of numeric ticks (categories)
    _marks: list[_Mark] = field(default_factory=list, repr=False)

    def _color(self, color: str | None) -> str:
        if color:
            return color
        used = sum(1 for m in self._marks if m.style.get("auto"))
        return PALETTE[used % len(PALETTE)]

    def line(
        self,
        xs: Iterable[float],
        ys: Iterable[float],
        *,
        color: str | None = None,
        width: float = 1.5,
        label: str = "",
        dash: str = "",
        step: bool = False,
    ) -> Axes:
        """A polyline (``step``: hold each value until the next x, for piecewise-constant commands)."""
        pts = list(zip(xs, ys))
        if step and pts:
            stepped = []
            for (x0, y0), (x1, _) in zip(pts, pts[1:]):
                stepped += [(x0, y0), (x1, y0)]
            pts = stepped + [pts[-1]]
        self._marks.append(
            _Mark(
                "line",
                tuple(pts),
                {"color": self._color(color), "width": width, "label": label, "dash": dash, "auto": color is None},
            )
        )
        return self

    def scatter(
        self, xs: Iterable[float], ys: Iterable[float], *, color: str | None = None, size_px: float = 2.0, label: str = ""
    ) -> Axes:
        """Dots of a fixed pixel size."""
        self._marks.append(
            _Mark(
                "scatter",
                tuple(zip(xs, ys)),
                {"color": self._color(color), "size": size_px, "label": label, "auto": color is None},
            )
        )
        return self

    def circle(self, x: float, y: float, r: float, *, fill: str = "#c8c8c8", stroke: str = "#555555", label: str = "") -> Axes:
        """A circle with a radius in data units."""
        self._marks.append(_Mark("circle", (x, y, r), {"fill": fill, "stroke": stroke, "label": label}))
        return self

    def polygon(
        self,
        points: Sequence[tuple[float, float]],
        *,
        fill: str = "#c8c8c8",
        stroke: str = "#555555",
        label: str = "",
        width: float = 1.0,
    ) -> Axes:
        """A closed polygon in data units."""
        self._marks.append(_Mark("polygon", tuple(points), {"fill": fill, "stroke": stroke, "label": label, "width": width}))
        return self

    def segment(
        self, x0: float, y0: float, x1: float, y1: float, *, color: str = "#444444", width: float = 3.0, label: str = ""
    ) -> Axes:
        """A straight segment (a wall)."""
        self._marks.append(
            _Mark("line", ((x0, y0), (x1, y1)), {"color": color, "width": width, "label": label, "dash": "", "auto": False})
        )
        return self

    def marker(
        self,
        x: float,
        y: float,
        *,
        shape: str = "circle",
        color: str = "#000000",
        size_px: float = 6.0,
        label: str = "",
        text: str = "",
    ) -> Axes:
        """A symbol of fixed pixel size: circle, square, triangle, cross or star; ``text`` beside it."""
        assert shape in ("circle", "square", "triangle", "cross", "star"), shape
        self._marks.append(
            _Mark("marker", (x, y), {"shape": shape, "color": color, "size": size_px, "label": label, "text": text})
        )
        return self

    def hline(self, y: float, *, color: str = "#888888", dash: str = "4 3", label: str = "") -> Axes:
        """A horizontal reference line across the panel."""
        self._marks.append(_Mark("hline", (y,), {"color": color, "dash": dash, "label": label}))
        return self

    def text(self, x: float, y: float, s: str, *, color: str = "#333333", size_px: float = 11.0) -> Axes:
        """A text label anchored at a data point."""
        self._marks.append(_Mark("text", (x, y, s), {"color": color, "size": size_px}))
        return self

    # ---- rendering ----------------------------------------------------------------------------

    def _extent(self) -> tuple[float, float, float, float]:
        xs: list[float] = []
        ys: list[float] = []
        for m in self._marks:
            if m.kind in ("line", "scatter", "polygon"):
                xs += [p[0] for p in m.data if _finite(p[0]) and _finite(p[1])]
                ys += [p[1] for p in m.data if _finite(p[0]) and _finite(p[1])]
            elif m.kind == "circle":
                x, y, r = m.data
                xs += [x - r, x + r]
                ys += [y - r, y + r]
            elif m.kind in ("marker", "text"):
                if _finite(m.data[0]) and _finite(m.data[1]):
                    xs.append(m.data[0])
                    ys.append(m.data[1])
            elif m.kind == "hline" and _finite(m.data[0]):
                ys.append(m.data[0])
        x0, x1 = (min(xs), max(xs)) if xs else (0.0, 1.0)
        y0, y1 = (min(ys), max(ys)) if ys else (0.0, 1.0)
        if self.xlim:
            x0, x1 = self.xlim
        if self.ylim:
            y0, y1 = self.ylim
        if x1 - x0 <= 0:
            x0, x1 = x0 - 0.5, x1 + 0.5
        if y1 - y0 <= 0:
            y0, y1 = y0 - 0.5, y1 + 0.5
        if not self.ylim:
            pad = 0.05 * (y1 - y0)
            y0, y1 = y0 - pad, y1 + pad
        if not self.xlim and self.equal_aspect:
            pad = 0.03 * (x1 - x0)
            x0, x1 = x0 - pad, x1 + pad
        return x0, x1, y0, y1

    def render(self, ox: float = 0.0, oy: float = 0.0, clip_id: str = "c0") -> str:
        """This panel as an SVG group whose top-left corner is at (ox, oy) px."""
        ml, mr, mt, mb = _MARGIN
        pw, ph = self.width_px - ml - mr, self.height_px - mt - mb
        x0, x1, y0, y1 = self._extent()
        sx, sy = pw / (x1 - x0), ph / (y1 - y0)
        if self.equal_aspect:
            s = min(sx, sy)
            cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
            x0, x1 = cx - pw / s / 2, cx + pw / s / 2
            y0, y1 = cy - ph / s / 2, cy + ph / s / 2
            sx = sy = s
        left, top = ox + ml, oy + mt

        def X(x: float) -> float:
            return left + (x - x0) * sx

        def Y(y: float) -> float:
            return top + ph - (y - y0) * sy

        out = [
            '<g font-family="sans-serif" font-size="11">',
            f'<clipPath id="{clip_id}"><rect x="{_f(left)}" y="{_f(top)}" width="{_f(pw)}" height="{_f(ph)}"/></clipPath>',
            f'<rect x="{_f(left)}" y="{_f(top)}" width="{_f(pw)}" height="{_f(ph)}" fill="#ffffff" stroke="#999999"/>',
        ]
        xticks = self.xticks
        if xticks is None:
            xticks = [(t, _tick_label(t)) for t in nice_ticks(x0, x1, max(2, int(pw / 70)))]
        for t, label in xticks:
            out.append(f'<line x1="{_f(X(t))}" y1="{_f(top)}" x2="{_f(X(t))}" y2="{_f(top + ph)}" stroke="#eeeeee"/>')
            out.append(f'<text x="{_f(X(t))}" y="{_f(top + ph + 13)}" text-anchor="middle" fill="#444444">{escape(label)}</text>')
        for t in nice_ticks(y0, y1, max(2, int(ph / 45))):
            out.append(f'<line x1="{_f(left)}" y1="{_f(Y(t))}" x2="{_f(left + pw)}" y2="{_f(Y(t))}" stroke="#eeeeee"/>')
            out.append(
                f'<text x="{_f(left - 4)}" y="{_f(Y(t) + 4)}" text-anchor="end" fill="#444444">{escape(_tick_label(t))}</text>'
            )
        out.append(f'<g clip-path="url(#{clip_id})">')
        for m in self._marks:
            out += self._draw(m, X, Y, sx, left, pw)
        out.append("</g>")
        if self.title:
            out.append(
                f'<text x="{_f(left + pw / 2)}" y="{_f(oy + 18)}" text-anchor="middle" font-size="13" '
                f'font-weight="bold">{escape(self.title)}</text>'
            )
        if self.xlabel:
            out.append(f'<text x="{_f(left + pw / 2)}" y="{_f(top + ph + 28)}" text-anchor="middle">{escape(self.xlabel)}</text>')
        if self.ylabel:
            yc = top + ph / 2
            out.append(
                f'<text x="{_f(ox + 12)}" y="{_f(yc)}" text-anchor="middle" '
                f'transform="rotate(-90 {_f(ox + 12)} {_f(yc)})">{escape(self.ylabel)}</text>'
            )
        if self.legend:
            out += self._legend(left + pw - 6, top + 6)
        out.append("</g>")
        return "\n".join(out)

    def _draw(self, m: _Mark, X: _Scale, Y: _Scale, scale: float, left: float, pw: float) -> list[str]:
        st = m.style
        if m.kind == "line":
            runs, cur = [], []
            for x, y in m.data:
                if _finite(x) and _finite(y):
                    cur.append(f"{_f(X(x))},{_f(Y(y))}")
                elif cur:
                    runs.append(cur)
                    cur = []
            if cur:
                runs.append(cur)
            dash = f' stroke-dasharray="{st["dash"]}"' if st["dash"] else ""
            return [
                f'<polyline points="{" ".join(r)}" fill="none" stroke="{st["color"]}" stroke-width="{st["width"]}"'
                f' stroke-linejoin="round"{dash}/>'
                for r in runs
                if len(r) > 1
            ]
        if m.kind == "scatter":
            return [
                f'<circle cx="{_f(X(x))}" cy="{_f(Y(y))}" r="{st["size"]}" fill="{st["color"]}"/>'
                for x, y in m.data
                if _finite(x) and _finite(y)
            ]
        if m.kind == "circle":
            x, y, r = m.data
            return [
                f'<circle cx="{_f(X(x))}" cy="{_f(Y(y))}" r="{_f(max(r * scale, 0.6))}" fill="{st["fill"]}" '
                f'stroke="{st["stroke"]}"/>'
            ]
        if m.kind == "polygon":
            pts = " ".join(f"{_f(X(x))},{_f(Y(y))}" for x, y in m.data)
            return [f'<polygon points="{pts}" fill="{st["fill"]}" stroke="{st["stroke"]}" stroke-width="{st["width"]}"/>']
        if m.kind == "hline":
            y = Y(m.data[0])
            return [
                f'<line x1="{_f(left)}" y1="{_f(y)}" x2="{_f(left + pw)}" y2="{_f(y)}" stroke="{st["color"]}" '
                f'stroke-dasharray="{st["dash"]}"/>'
            ]
        if m.kind == "text":
            x, y, s = m.data
            return [f'<text x="{_f(X(x))}" y="{_f(Y(y))}" fill="{st["color"]}" font-size="{st["size"]}">{escape(s)}</text>']
        x, y = m.data
        if not (_finite(x) and _finite(y)):
            return []
        size = st["size"]
        assert isinstance(size, (int, float)), size
        out = [_symbol(str(st["shape"]), X(x), Y(y), float(size), str(st["color"]))]
        if st["text"]:
            out.append(
                f'<text x="{_f(X(x) + size + 3)}" y="{_f(Y(y) - size - 2)}" font-weight="bold">{escape(str(st["text"]))}</text>'
            )
        return out

    def _legend(self, right: float, top: float) -> list[str]:
        entries = [(m.style["label"], m) for m in self._marks if m.style.get("label")]
        if not entries:
            return []
        w = 22 + 6.5 * max(len(str(label)) for label, _ in entries)
        out = [
            f'<rect x="{_f(right - w)}" y="{_f(top)}" width="{_f(w)}" height="{_f(6 + 15 * len(entries))}" '
            f'fill="#ffffff" fill-opacity="0.85" stroke="#cccccc"/>'
        ]
        for i, (label, m) in enumerate(entries):
            y = top + 13 + 15 * i
            x = right - w + 4
            st = m.style
            if m.kind == "line":
                out.append(
                    f'<line x1="{_f(x)}" y1="{_f(y - 4)}" x2="{_f(x + 12)}" y2="{_f(y - 4)}" stroke="{st["color"]}"'
                    f' stroke-width="2"/>'
                )
            elif m.kind in ("circle", "polygon"):
                out.append(
                    f'<rect x="{_f(x + 1)}" y="{_f(y - 9)}" width="10" height="10" fill="{st["fill"]}" stroke="{st["stroke"]}"/>'
                )
            elif m.kind == "marker":
                out.append(_symbol(str(st["shape"]), x + 6, y - 4, 4.5, str(st["color"])))
            else:
                out.append(f'<circle cx="{_f(x + 6)}" cy="{_f(y - 4)}" r="2.5" fill="{st.get("color", "#000")}"/>')
            out.append(f'<text x="{_f(x + 17)}" y="{_f(y)}">{escape(str(label))}</text>')
        return out


def _symbol(shape: str, x: float, y: float, s: float, color: str) -> str:
    if shape == "circle":
        return f'<circle cx="{_f(x)}" cy="{_f(y)}" r="{_f(s)}" fill="{color}" stroke="#000000"/>'
    if shape == "square":
        return f'<rect x="{_f(x - s)}" y="{_f(y - s)}" width="{_f(2 * s)}" height="{_f(2 * s)}" fill="{color}" stroke="#000000"/>'
    if shape == "triangle":
        pts = f"{_f(x)},{_f(y - s)} {_f(x + s)},{_f(y + s)} {_f(x - s)},{_f(y + s)}"
        return f'<polygon points="{pts}" fill="{color}" stroke="#000000"/>'
    if shape == "cross":
        return (
            f'<path d="M{_f(x - s)} {_f(y - s)}L{_f(x + s)} {_f(y + s)}M{_f(x - s)} {_f(y + s)}L{_f(x + s)} {_f(y - s)}"'
            f' stroke="{color}" stroke-width="2.5"/>'
        )
    star = []
    for k in range(10):
        r = s * (1.0 if k % 2 == 0 else 0.45)
        a = -math.pi / 2 + k * math.pi / 5
        star.append(f"{_f(x + r * math.cos(a))},{_f(y + r * math.sin(a))}")
    return f'<polygon points="{" ".join(star)}" fill="{color}" stroke="#000000"/>'


def figure(panels: Sequence[Axes], columns: int = 1, title: str = "", ids: str = "p") -> str:
    """Several panels in a grid (row by row) as one standalone ``<svg>`` element.

    ``ids`` prefixes clip-path ids, so that several figures can be inlined in one HTML page.
    """
    assert panels and columns >= 1
    rows = [panels[i : i + columns] for i in range(0, len(panels), columns)]
    head = 24 if title else 0
    widths = [sum(p.width_px for p in row) for row in rows]
    heights = [max(p.height_px for p in row) for row in rows]
    W, H = max(widths), head + sum(heights)
    out = [
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" viewBox="0 0 {W} {H}">',
        f'<rect width="{W}" height="{H}" fill="#ffffff"/>',
    ]
    if title:
        out.append(
            f'<text x="{W / 2}" y="17" text-anchor="middle" font-family="sans-serif" font-size="14" '
            f'font-weight="bold">{escape(title)}</text>'
        )
    y, n = float(head), 0
    for row, h in zip(rows, heights):
        x = 0.0
        for p in row:
            out.append(p.render(x, y, clip_id=f"{ids}{n}"))
            x += p.width_px
            n += 1
        y += h
    out.append("</svg>")
    return "\n".join(out) + "\n"


def line_plot(
    series: Mapping[str, tuple[Sequence[float], Sequence[float]]],
    *,
    title: str = "",
    xlabel: str = "",
    ylabel: str = "",
    width_px: int = 520,
    height_px: int = 260,
    step: bool = False,
) -> str:
    """One panel of named (xs, ys) series as a standalone ``<svg>``."""
    ax = Axes(title=title, xlabel=xlabel, ylabel=ylabel, width_px=width_px, height_px=height_px)
    for name, (xs, ys) in series.items():
        ax.line(xs, ys, label=name, step=step)
    return figure([ax])


__all__ = ["PALETTE", "Axes", "figure", "line_plot", "nice_ticks"]
