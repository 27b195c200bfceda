"""Render a report Document as one self-contained HTML file that works offline.

Everything is inline: one <style> element, inline SVG plots, MathML equations; no scripts,
fonts, images or links off the machine. A Content-Security-Policy of ``default-src 'none'``
makes the browser refuse any request the page might still try to make.
"""

from __future__ import annotations

import html

from proofs.report.document import (
    Badge,
    Bullets,
    Code,
    Document,
    Figure,
    Inline,
    Link,
    Listing,
    Math,
    Note,
    Para,
    Section,
    Strong,
    Table,
    Text,
)

CSP = "default-src 'none'; style-src 'unsafe-inline'"

_STYLE = """
:root { --pass:#1a7f37; --fail:#cf222e; --warn:#9a6700; --info:#0969da; --neutral:#57606a; }
* { box-sizing: border-box; }
body { margin: 0; font: 15px/1.5 system-ui, -apple-system, "Segoe UI", sans-serif; color: #1f2328;
       background: #fff; }
header { padding: 24px 40px 12px; border-bottom: 1px solid #d0d7de; background: #f6f8fa; }
header h1 { margin: 0 0 4px; font-size: 26px; }
header p { margin: 0; color: var(--neutral); }
nav { padding: 8px 40px; border-bottom: 1px solid #d0d7de; font-size: 14px; }
nav a { margin-right: 16px; }
main { padding: 8px 40px 40px; max-width: 1400px; }
h2 { margin-top: 36px; padding-bottom: 4px; border-bottom: 1px solid #d0d7de; }
h3 { margin-top: 24px; } h4 { margin-top: 18px; }
a { color: var(--info); text-decoration: none; }
code, pre { font: 13px/1.45 ui-monospace, "DejaVu Sans Mono", monospace; }
code { background: #f6f8fa; padding: 1px 4px; border-radius: 4px; }
table { border-collapse: collapse; margin: 10px 0 18px; font-size: 14px; }
caption { text-align: left; color: var(--neutral); padding: 4px 0; caption-side: top; }
th, td { border: 1px solid #d0d7de; padding: 4px 8px; vertical-align: top; text-align: left; }
th { background: #f6f8fa; }
td:first-child code { white-space: nowrap; }
td.num { text-align: right; font-variant-numeric: tabular-nums; }
.badge { display: inline-block; padding: 0 7px; border-radius: 10px; font-size: 12.5px; font-weight: 600;
         color: #fff; white-space: nowrap; }
.badge.pass { background: var(--pass); } .badge.fail { background: var(--fail); }
.badge.warn { background: var(--warn); } .badge.info { background: var(--info); }
.badge.neutral { background: var(--neutral); }
.note { border-left: 4px solid var(--info); background: #ddf4ff; padding: 8px 12px; margin: 10px 0; }
.note.pass { border-color: var(--pass); background: #dafbe1; }
.note.fail { border-color: var(--fail); background: #ffebe9; }
.note.warn { border-color: var(--warn); background: #fff8c5; }
.note.neutral { border-color: var(--neutral); background: #f6f8fa; }
pre.listing { background: #f6f8fa; padding: 8px 0; border: 1px solid #d0d7de; overflow-x: auto; }
pre.listing span { display: block; padding: 0 12px; border-left: 4px solid transparent; }
pre.listing span.pass { border-color: var(--pass); }
pre.listing span.fail { border-color: var(--fail); background: #ffebe9; }
pre.listing span.warn { border-color: var(--warn); background: #fff8c5; }
pre.listing span.info { border-color: var(--info); }
figure { margin: 12px 0 20px; display: inline-block; vertical-align: top; margin-right: 20px; }
figure svg { max-width: 100%; height: auto; border: 1px solid #d0d7de; background: #fff; }
figcaption { color: var(--neutral); font-size: 13.5px; max-width: 640px; }
math { font-size: 1.05em; }
"""


def _inline(x: Inline) -> str:
    match x:
        case str():
            return html.escape(x)
        case Code(t):
            return f"<code>{html.escape(t)}</code>"
        case Strong(t):
            return f"<strong>{html.escape(t)}</strong>"
        case Badge(t, tone, title):
            tip = f' title="{html.escape(title)}"' if title else ""
            return f'<span class="badge {tone}"{tip}>{html.escape(t)}</span>'
        case Math(mathml, _):
            return mathml
        case Link(t, href):
            return f'<a href="{html.escape(href)}">{html.escape(t)}</a>'
    raise AssertionError(x)


def _text(t: Text) -> str:
    return "".join(_inline(x) for x in t)


def _table(t: Table) -> list[str]:
    out = ["<table>"]
    if t.caption:
        out.append(f"<caption>{html.escape(t.caption)}</caption>")
    if any(t.header):  # a record table (field, value) has no header row
        out.append("<thead><tr>" + "".join(f"<th>{html.escape(h)}</th>" for h in t.header) + "</tr></thead>")
    out.append("<tbody>")
    for row in t.rows:
        cells = "".join(
            f'<td class="num">{_text(c)}</td>' if i in t.numeric else f"<td>{_text(c)}</td>" for i, c in enumerate(row)
        )
        out.append(f"<tr>{cells}</tr>")
    out.append("</tbody></table>")
    return out


def _block(b: object, level: int) -> list[str]:
    match b:
        case Section():
            return _section(b, level + 1)
        case Para(content):
            return [f"<p>{_text(content)}</p>"]
        case Note(content, tone):
            return [f'<div class="note {tone}">{_text(content)}</div>']
        case Bullets(items):
            return ["<ul>", *(f"<li>{_text(i)}</li>" for i in items), "</ul>"]
        case Table():
            return _table(b)
        case Listing(lines, legend):
            body = "".join(f'<span class="{tone}">{html.escape(line) or " "}</span>' for tone, line in lines)
            out = [f'<pre class="listing">{body}</pre>']
            if legend:
                out.append(f"<p>{_text(legend)}</p>")
            return out
        case Figure(svg, caption, anchor):
            ident = f' id="{html.escape(anchor)}"' if anchor else ""
            return [f"<figure{ident}>{svg}<figcaption>{html.escape(caption)}</figcaption></figure>"]
    raise AssertionError(b)


def _section(s: Section, level: int) -> list[str]:
    h = min(level, 6)
    out = [f'<section id="{html.escape(s.anchor)}">', f"<h{h}>{html.escape(s.title)}</h{h}>"]
    for b in s.blocks:
        out.extend(_block(b, level))
    out.append("</section>")
    return out


def render_html(doc: Document) -> str:
    """The whole report as an HTML5 document."""
    toc = "".join(f'<a href="#{html.escape(s.anchor)}">{html.escape(s.title)}</a>' for s in doc.sections)
    body: list[str] = []
    for s in doc.sections:
        body.extend(_section(s, 2))
    return (
        "\n".join(
            [
                "<!DOCTYPE html>",
                '<html lang="en">',
                "<head>",
                '<meta charset="utf-8">',
                f'<meta http-equiv="Content-Security-Policy" content="{CSP}">',
                '<meta name="viewport" content="width=device-width, initial-scale=1">',
                f"<title>{html.escape(doc.title)}</title>",
                f"<style>{_STYLE}</style>",
                "</head>",
                "<body>",
                f"<header><h1>{html.escape(doc.title)}</h1><p>{html.escape(doc.subtitle)}</p></header>",
                f"<nav>{toc}</nav>",
                "<main>",
                *body,
                "</main>",
                "</body>",
                "</html>",
            ]
        )
        + "\n"
    )
