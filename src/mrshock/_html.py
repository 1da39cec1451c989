"""Small HTML helpers shared by the report and the studies' report sections (lowest layer)."""

from __future__ import annotations

import base64
import html
from collections.abc import Sequence
from pathlib import Path

#: The style sheet of mrshock's HTML pages (the design report, the design study).
PAGE_CSS = """
body{font-family:system-ui,-apple-system,Segoe UI,Roboto,sans-serif;max-width:1100px;margin:2em auto;
padding:0 1em;color:#222;line-height:1.45}
h1{border-bottom:2px solid #345;padding-bottom:.2em}h2{color:#345;margin-top:2em}
table{border-collapse:collapse;margin:.6em 0}td,th{border:1px solid #ccc;padding:.25em .6em;
text-align:right}th{background:#eef2f6}td.l,th.l{text-align:left}
.ok{color:#176b2c}.info{color:#345}.warning{color:#9a6200}.error{color:#b00020;font-weight:bold}
img{max-width:100%;border:1px solid #ddd;margin:.5em 0}.note{color:#555;font-size:.92em}
"""


def figure_html(path: Path, alt: str) -> str:
    """An <img> with the PNG embedded (base64), so the HTML stands alone."""
    data = base64.b64encode(Path(path).read_bytes()).decode("ascii")
    return f'<img alt="{html.escape(alt)}" src="data:image/png;base64,{data}">'


def table_html(header: Sequence[str], rows: Sequence[Sequence[object]], left: int = 1) -> str:
    """An HTML table; the first ``left`` columns left-aligned."""

    def cell(tag, j, v):
        cls = ' class="l"' if j < left else ""
        return f"<{tag}{cls}>{html.escape(str(v))}</{tag}>"

    head = "".join(cell("th", j, h) for j, h in enumerate(header))
    body = "".join(
        "<tr>" + "".join(cell("td", j, v) for j, v in enumerate(r)) + "</tr>" for r in rows
    )
    return f"<table><tr>{head}</tr>{body}</table>"
