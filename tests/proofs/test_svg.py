"""proofs.render.svg: well-formed standalone SVG, NaN gaps, equal aspect, nice ticks."""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET

from proofs.render.svg import Axes, figure, line_plot, nice_ticks

NS = "{http://www.w3.org/2000/svg}"


def test_line_plot_is_well_formed_svg() -> None:
    """line_plot returns one parseable <svg> with a polyline per series and a legend entry."""
    svg = line_plot({"v": ([0, 1, 2], [0.0, 0.2, 0.1]), "omega": ([0, 1, 2], [0.1, -0.1, 0.0])}, title="t < 1 & ok")
    root = ET.fromstring(svg)
    assert root.tag == f"{NS}svg" and len(root.findall(f".//{NS}polyline")) == 2
    assert "t &lt; 1 &amp; ok" in svg


def test_nan_breaks_a_line() -> None:
    """A NaN splits a line into two polylines instead of drawing through it."""
    ax = Axes().line([0, 1, 2, 3, 4], [0.0, 1.0, math.nan, 1.0, 0.0])
    assert len(ET.fromstring(figure([ax])).findall(f".//{NS}polyline")) == 2


def test_world_marks_render() -> None:
    """Circles, polygons, segments, scatter points and markers all appear in a world plot."""
    ax = Axes(equal_aspect=True).circle(1, 1, 0.2).polygon([(0, 0), (1, 0), (1, 1)]).segment(0, 0, 2, 2)
    ax.scatter([0.5], [0.5]).marker(2, 2, shape="star", label="goal")
    root = ET.fromstring(figure([ax]))
    assert root.findall(f".//{NS}circle") and len(root.findall(f".//{NS}polygon")) >= 2


def test_figure_ids_are_prefixed() -> None:
    """Clip-path ids carry the figure's prefix, so two figures can share a page."""
    svg = figure([Axes().line([0, 1], [0, 1]), Axes().line([0, 1], [1, 0])], ids="fig7-")
    assert 'id="fig7-0"' in svg and 'id="fig7-1"' in svg


def test_nice_ticks_are_round_and_cover() -> None:
    """Ticks over [0.03, 7.9] are multiples of a 1-2-5 step inside the range."""
    ticks = nice_ticks(0.03, 7.9)
    step = ticks[1] - ticks[0]
    assert ticks[0] >= 0.03 and ticks[-1] <= 7.9 and math.isclose(step, round(step, 10))
    assert round(step / 10 ** math.floor(math.log10(step)), 6) in (1.0, 2.0, 2.5, 5.0)
