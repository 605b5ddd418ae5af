"""Name the older BehaVerify syntax a rejected .tree file uses, and its 1.0.0 spelling.

BehaVerify's examples predate its 1.0.0 grammar in several ways (the SEFM 2023
and VMCAI 2024 artifacts, the 2022 examples/). When BehaVerify 1.0.0 rejects a
file, `older_syntax(text)` finds the first construct of an older version, so
the import's error points at it and says what to write instead. The scan is
textual (comments `#{ … }#` are blanked first); it only runs on a file
BehaVerify already rejected, so a false hint cannot change a verdict.
"""
from __future__ import annotations

import re
from typing import NamedTuple


class OldSyntax(NamedTuple):
    line: int
    col: int
    what: str   # the older construct, as found
    fix: str    # what BehaVerify 1.0.0 expects instead


# operator names of older BehaVerify versions and their 1.0.0 spelling
RENAMED = {"equal": "eq", "not_equal": "neq", "less_than_or_equal": "lte", "greater_than_or_equal": "gte",
           "less_than": "lt", "greater_than": "gt", "addition": "add", "subtraction": "sub",
           "multiplication": "mult", "division": "idiv", "negative": "neg"}

_COMMENT = re.compile(r"#\{.*?\}#", re.S)

# (pattern, what, fix); the first match in the file wins
_RULES = [
    (re.compile(r"\{\s*'nodes'\s*:"), "a `.behave` dump (a Python dict of nodes with their generated SMV "
     "modules: an older BehaVerify's intermediate output, not a model)",
     "write the model as a 1.0.0 .tree: each 'composite' entry as `composite { NAME sequence|selector|parallel "
     "policy success_on_all … children { … } }`, each 'decorator' as `decorator { NAME X_is_Y X … Y … child { … } }`, "
     "each 'leaf' as a check or an action with its statements, the `_stage_k` variables as one variable each"),
    (re.compile(r"#comment#"), "the comment marker `#comment# … #end_comment#`",
     "write comments as `#{ … }#`"),
    (re.compile(r"\b(environment_statement|environment_variables|update_values)\b"),
     "the pre-1.0 environment block (`environment { environment_variables … update_values … }`)",
     "declare the variables as `variable { env NAME VAR … }` and write the update as "
     "`environment_update { variable_statement { … } }`"),
    (re.compile(r"\bcheck_environment\b"), "`check_environment`", "write `environment_check`"),
    (re.compile(r"'(\w+)'\s*:="), "a quoted name before `:=`",
     "write the constant or argument name unquoted (`x_max := 7`) and use it unquoted (`x_max`): "
     "a quoted word is an enumeration member in 1.0.0"),
    (re.compile(r"\(\s*(" + "|".join(sorted(RENAMED, key=len, reverse=True)) + r")\s*,"),
     "an operator of the older spelling", "1.0.0 spells them " + ", ".join(f"{a} -> {b}" for a, b in RENAMED.items())),
    (re.compile(r"\{\s*range\s*,"), "`{range, lo, hi, cond}`",
     "write `(loop, v, [lo, hi] such_that cond, v)`"),
    (re.compile(r"\b(check|environment_check|action)\s*\{\s*\w+\s+(?!arguments\b)(?=read_variables|local_variables)"),
     "a node without `arguments {}`", "add `arguments {}` after the node's name"),
    (re.compile(r"\b(?!at\b)([A-Za-z_]\w*)[ \t]+(-\d+)\b"), "a stage written `VAR -k`",
     "write `VAR` for the last stage (1.0.0's default) or `VAR at k` for stage k >= 0"),
]


def older_syntax(text: str) -> OldSyntax | None:
    """The first older-BehaVerify construct in `text`, or None."""
    blank = _COMMENT.sub(lambda m: re.sub(r"[^\n]", " ", m.group()), text)
    found = []
    for pattern, what, fix in _RULES:
        m = pattern.search(blank)
        if m:
            found.append((m.start(), what, fix))
    head = blank.lstrip()
    if head and not head.startswith("configuration"):
        start = len(blank) - len(head)
        found.append((start, "a file that does not start with `configuration {}`",
                      "start the file with `configuration {}` and `enumerations { … }` (both may be empty)"))
    if not found:
        return None
    pos, what, fix = min(found, key=lambda f: f[0])
    line = blank.count("\n", 0, pos) + 1
    col = pos - (blank.rfind("\n", 0, pos) + 1) + 1
    return OldSyntax(line, col, what, fix)
