"""One self-contained HTML file: page skeleton, inline CSS and JS, the data as JSON.

The data goes into ``<script type="application/json" id="report-data">``,
escaped so that no string of the model can end that element or start markup:
every ``<``, ``>`` and ``&`` becomes a JSON ``\\u00XX`` escape and the JSON is
pure ASCII (so U+2028/U+2029 are escaped too). The script reads it with
``JSON.parse(el.textContent)`` and builds the page with ``textContent`` and
attribute setters only, never ``innerHTML`` of model text. The page loads
nothing from the network, and a Content-Security-Policy lets only its own
script (by hash) run.
"""
from __future__ import annotations

import base64
import hashlib
import html
import json
import re
from importlib import resources

_PLACEHOLDER = re.compile(r"\{\{(title|css|js|data|csp)\}\}")


def embed_json(data) -> str:
    """`data` as JSON safe inside a <script> element (see module doc)."""
    text = json.dumps(data, ensure_ascii=True, separators=(",", ":"), default=str)
    return text.replace("<", "\\u003c").replace(">", "\\u003e").replace("&", "\\u0026")


def _asset(name: str) -> str:
    return resources.files(__package__).joinpath("assets", name).read_text(encoding="utf-8")


def render_html(data: dict) -> str:
    """The page for report `data` (report/data.py)."""
    parts = {
        "title": html.escape(str(data.get("title", "btm-verify report"))),
        "css": _asset("report.css"),
        "js": _asset("report.js"),
        "data": embed_json(data),
    }
    # only our own script may run: its hash is the page's whole script-src
    digest = hashlib.sha256(f"\n{parts['js']}\n".encode()).digest()
    parts["csp"] = f"'sha256-{base64.b64encode(digest).decode()}'"
    for key in ("css", "js"):  # the assets are ours; make sure they cannot end their element
        if re.search(r"</(style|script)", parts[key], re.I):
            raise ValueError(f"report asset {key} contains a closing tag")
    return _PLACEHOLDER.sub(lambda m: parts[m.group(1)], _asset("page.html"))
