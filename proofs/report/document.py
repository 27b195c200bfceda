"""The report as a small document tree, built once and rendered to both HTML and Markdown.

Text is always plain text (renderers escape it); only ``Math.mathml`` and ``Figure.svg`` carry
markup, and both are produced by navproof's own code (sympy's MathML printer, proofs.render.svg).
"""

from __future__ import annotations

from dataclasses import dataclass

#: Tones a badge or a listing line can take; renderers map them to colours or markers.
TONES = ("pass", "fail", "warn", "info", "neutral")


@dataclass(frozen=True)
class Code:
    """Monospace text (an id, a formula as text, a file name)."""

    text: str


@dataclass(frozen=True)
class Strong:
    """Emphasised text."""

    text: str


@dataclass(frozen=True)
class Badge:
    """A verdict or status word with a tone."""

    text: str
    tone: str = "neutral"
    title: str = ""  # hover text in HTML (e.g. the witness)

    def __post_init__(self) -> None:
        assert self.tone in TONES, self.tone


@dataclass(frozen=True)
class Math:
    """An equation: presentation MathML for HTML and a plain-text form for Markdown."""

    mathml: str
    text: str


@dataclass(frozen=True)
class Link:
    """A link inside the report (``#anchor``) or to a file beside it (relative path)."""

    text: str
    href: str

    def __post_init__(self) -> None:
        # The report must work offline: nothing may point off the machine.
        assert "://" not in self.href and not self.href.startswith("//"), self.href


Inline = str | Code | Strong | Badge | Math | Link
Text = tuple[Inline, ...]


@dataclass(frozen=True)
class Para:
    """A paragraph."""

    content: Text


@dataclass(frozen=True)
class Bullets:
    """A bulleted list."""

    items: tuple[Text, ...]


@dataclass(frozen=True)
class Table:
    """A table; every cell is a run of inlines."""

    header: tuple[str, ...]
    rows: tuple[tuple[Text, ...], ...]
    caption: str = ""
    numeric: tuple[int, ...] = ()  # columns to right-align

    def __post_init__(self) -> None:
        assert all(len(r) == len(self.header) for r in self.rows), self.header


@dataclass(frozen=True)
class Listing:
    """Monospace lines, each with a tone (pseudocode with per-branch coverage)."""

    lines: tuple[tuple[str, str], ...]  # (tone, text)
    legend: Text = ()

    def __post_init__(self) -> None:
        assert all(t in TONES for t, _ in self.lines)


@dataclass(frozen=True)
class Figure:
    """An inline SVG plot with a caption."""

    svg: str
    caption: str
    anchor: str = ""  # id for links to the figure


@dataclass(frozen=True)
class Note:
    """A call-out paragraph with a tone."""

    content: Text
    tone: str = "info"


@dataclass(frozen=True)
class Section:
    """A titled section; ``anchor`` is its id for links and the table of contents."""

    anchor: str
    title: str
    blocks: tuple[Block, ...]


Block = Para | Bullets | Table | Listing | Figure | Note | Section


@dataclass(frozen=True)
class Document:
    """The whole report."""

    title: str
    subtitle: str
    sections: tuple[Section, ...]


def text(*parts: Inline) -> Text:
    """A run of inlines from arguments (sugar for building cells)."""
    return tuple(parts)
