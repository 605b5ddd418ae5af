"""Read a BehaviorTree.CPP XML file into plain `XNode`s with line numbers.

The stdlib expat parser is used (no lxml needed): it reports the line and
column of every start tag, so each node, and each error, points into the XML.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from xml.parsers import expat

from ..errors import BtmError, Location


@dataclass
class XNode:
    """One XML element: its tag, attributes (in file order), position and children."""

    tag: str
    attrs: dict
    loc: Location
    children: list = field(default_factory=list)

    def attr(self, key: str, default=None):
        return self.attrs.get(key, default)


def xml_error(message: str, loc: Location | None, hint: str | None = None) -> BtmError:
    return BtmError(message, loc, hint)


def parse_xml_text(text: str, file: str) -> XNode:
    """The root element of `text`; malformed XML is a located BtmError."""
    parser = expat.ParserCreate()
    stack: list[XNode] = []
    root: list[XNode] = []

    def start(tag, attrs):
        loc = Location(file, parser.CurrentLineNumber, parser.CurrentColumnNumber + 1)
        node = XNode(tag, dict(attrs), loc)
        (stack[-1].children if stack else root).append(node)
        stack.append(node)

    def end(_tag):
        stack.pop()

    parser.StartElementHandler = start
    parser.EndElementHandler = end
    try:
        parser.Parse(text, True)
    except expat.ExpatError as exc:
        raise xml_error(f"not well-formed XML: {expat.ErrorString(exc.code)}",
                        Location(file, exc.lineno, exc.offset + 1),
                        "fix the XML; BT.CPP and Groot reject it too") from None
    if not root:
        raise xml_error("no XML element found", Location(file, 1, 1), "give a <root> element")
    return root[0]


def read_xml(path: str | Path) -> XNode:
    """Read and parse the XML file at `path` (missing or unreadable: a BtmError)."""
    p = Path(path)
    try:
        data = p.read_bytes()
    except FileNotFoundError:
        raise BtmError(f"no such file: {p}", None, "check the path") from None
    except IsADirectoryError:
        raise BtmError(f"{p} is a folder, not an XML file", None) from None
    except OSError as exc:
        raise BtmError(f"cannot read {p}: {exc.strerror}", None) from None
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise BtmError(f"{p} is not UTF-8 text ({exc.reason} at byte {exc.start})",
                       Location(str(p), 1, 1)) from None
    return parse_xml_text(text, str(p))
