"""The `--leaves FILE.bt` side file: .bt declarations that refine an imported tree.

* `action NAME { … }`, `check NAME = …`, `env_check NAME = …` where NAME is a
  node library ID (`action Spin { … }`) give every leaf of that ID this body;
  where NAME is a node's name in the imported tree (`action SpinRecovery { … }`)
  only that leaf. A name wins over an ID.
* Every other declaration (const, enum, blackboard, environment, define,
  table, monitor, update, prerequisite, spec, import) is added as written.
* `model`, `tree` and `subtree` are refused: the tree comes from the XML.

The file is parsed with the .bt grammar first, so syntax errors are located in
it; its declarations are then copied as text, and `btcpp/importer.py` maps any
later error back to this file's lines.
"""
from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

from ..errors import BtmError, Location

DECL_WORDS = ("const", "enum", "blackboard", "environment", "define", "table", "monitor", "check",
              "env_check", "action", "update", "prerequisite", "spec", "import", "view", "model",
              "tree", "subtree")
LEAF_WORDS = ("action", "check", "env_check")
_TOKEN = re.compile(r'#[^\n]*|//[^\n]*|"[^"\n]*"|[{}()]|[A-Za-z_][A-Za-z0-9_]*|\n|.', re.S)


@dataclass
class Chunk:
    """One top-level declaration: its keyword, name, text and first line."""

    word: str
    name: str
    text: str
    line: int


@dataclass
class LeavesFile:
    file: str
    chunks: list

    def bodies(self) -> dict:
        """name -> Chunk for the leaf declarations."""
        return {c.name: c for c in self.chunks if c.word in LEAF_WORDS}

    def others(self) -> list:
        return [c for c in self.chunks if c.word not in LEAF_WORDS]

    def declared(self) -> set:
        return {c.name for c in self.chunks if c.name}


def split_decls(text: str) -> list[tuple[str, int, int]]:
    """(keyword, offset, line) of each top-level declaration (brace depth 0)."""
    out, depth, line, prev_word = [], 0, 1, None
    for mt in _TOKEN.finditer(text):
        tok = mt.group()
        if tok == "\n":
            line += 1
        elif tok in "{(":
            depth += 1
        elif tok in "})":
            depth -= 1
        elif depth == 0 and tok in DECL_WORDS and prev_word != "import":
            out.append((tok, mt.start(), line))
        if tok[0].isalpha() or tok[0] == "_":
            prev_word = tok
        elif not tok.isspace():
            prev_word = None
    return out


def read_leaves(path: str | Path) -> LeavesFile:
    from ..dsl.parser import parse

    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8-sig")
    except FileNotFoundError:
        raise BtmError(f"no such leaves file: {p}", None, "check the --leaves path") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise BtmError(f"cannot read the leaves file {p}: {exc}", None) from None
    parse(text, str(p))  # syntax errors, located in the leaves file
    starts = split_decls(text)
    chunks = []
    for i, (word, off, line) in enumerate(starts):
        end = starts[i + 1][1] if i + 1 < len(starts) else len(text)
        if word in ("model", "tree", "subtree"):
            raise BtmError(f"a leaves file cannot declare a {word}", Location(str(p), line, 1),
                           "the tree comes from the XML; give leaf bodies, variables and an environment")
        m = re.match(r"\w+\s+([A-Za-z_][A-Za-z0-9_]*)", text[off:end])
        name = m.group(1) if m and word not in ("blackboard", "environment", "update", "prerequisite") else ""
        chunks.append(Chunk(word, name, text[off:end].rstrip() + "\n", line))
    return LeavesFile(str(p), chunks)


def renamed(chunk: Chunk, new_name: str) -> str:
    """The chunk's text declaring `new_name` instead of its own name."""
    return re.sub(rf"^({chunk.word}\s+){re.escape(chunk.name)}\b", rf"\g<1>{new_name}", chunk.text, count=1)
