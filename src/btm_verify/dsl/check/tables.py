"""Tables: inline rows or a CSV file, checked against the parameter domains."""
from __future__ import annotations

from pathlib import Path

from ...errors import Location
from .. import ast_nodes as P
from .. import model as m
from ..limits import check_size
from ..valueset import Span, box_size, box_values
from .common import _err, _fmt, _in_domain, input_file, type_column


class Tables:
    """Part of `Checker`: `table` declarations → `model.Table`."""

    def _table(self, d: P.TableDecl) -> m.Table:
        if d.name in self.tables:
            return self.tables[d.name]
        params = []
        for pname, ptype, ploc in d.params:
            if ptype is not None:
                params.append(self._type(ptype))
            elif pname in self.variables:
                params.append(self.variables[pname].type)
            else:
                raise _err(f"table parameter '{pname}' has no type and there is no variable '{pname}'",
                           ploc, f"write `{pname}: TYPE`, e.g. `{pname}: 0..9`")
        result = self._type(d.result)
        default = None
        if d.default is not None:
            default = self._const_value(d.default, result, f"the default of table '{d.name}'")
        rows: dict = {}
        if d.file is None:
            rows = self._inline_rows(d, params, result)
        else:
            rows = self._csv(d, params, result)
        if default is None:
            total = 1
            for p in params:
                total *= len(p.values())
            if len(rows) != total:
                missing = next(k for k in box_values(tuple(type_column(p) for p in params)) if k not in rows)
                raise _err(f"table '{d.name}' has no row for {_fmt(missing)} "
                           f"({len(rows)} of {total} keys given)", d.loc,
                           "add the missing rows or an `else` value")
        source = str(self.base_dir / d.file) if d.file else None
        t = m.Table(d.name, tuple(params), result, rows, default, d.loc, source)
        self.tables[d.name] = t
        return t

    def _inline_rows(self, d: P.TableDecl, params, result) -> dict:
        """Rows `key: value` (a key component may be a range) → {key tuple: value}.
        Keys are checked against the parameter domains before any is enumerated."""
        rows: dict = {}
        for key_ast, val_ast, loc in d.rows:
            if isinstance(key_ast, P.TupleE):
                cols = [self._key_column(c, pt) for c, pt in zip(key_ast.items, list(params) + [None] * len(key_ast.items))]
                if len(cols) != len(params):
                    raise _err(f"row key has {len(cols)} components, table '{d.name}' has "
                               f"{len(params)} parameters", key_ast.loc)
            else:
                if len(params) != 1:
                    raise _err(f"table '{d.name}' has {len(params)} parameters; write the key as a tuple",
                               key_ast.loc)
                cols = [self._key_column(key_ast, params[0])]
            for i, (col, pt) in enumerate(zip(cols, params)):
                outside = [v for v in _col_ends(col) if not _in_domain(v, pt)]
                if outside:
                    raise _err(f"key component {i + 1} = {_fmt(outside[0])} is outside the parameter's "
                               f"domain {pt}", key_ast.loc, f"use keys in {pt}")
            value = self._const_value(val_ast, result, "the table value")
            check_size(len(rows) + box_size(tuple(cols)), loc, f"table '{d.name}'")
            for key in box_values(tuple(cols)):
                if key in rows:
                    raise _err(f"row {_fmt(key)} of table '{d.name}' is given twice", loc,
                               "remove one of the rows")
                rows[key] = value
        return rows

    def _key_column(self, ast, t):
        """A key component; an enum member belonging to several enums takes the
        parameter's enum (enums.py)."""
        with self._hinting(t):
            return self._set_column(ast)[0]

    def _parse_cell(self, text, t):
        s = text.strip()
        if isinstance(t, m.IntType):
            try:
                return int(s)
            except ValueError:
                return None
        if isinstance(t, m.BoolType):
            return {"true": True, "false": False, "TRUE": True, "FALSE": False,
                    "1": True, "0": False}.get(s)
        return s

    def _csv(self, d: P.TableDecl, params, result) -> dict:
        path = input_file(self.base_dir, d.file, d.file_loc, "table file")
        shown = str(path) if not Path(d.file).is_absolute() else d.file
        types = list(params) + [result]
        rows = {}
        try:
            text = path.read_text(encoding="utf-8-sig")  # a byte order mark is not part of the header
        except (OSError, UnicodeDecodeError) as exc:
            raise _err(f"cannot read table file \"{d.file}\": {exc}", d.file_loc) from None
        lines = text.splitlines()
        if not lines:
            raise _err(f"table file \"{d.file}\" is empty", d.file_loc,
                       "give a header row and one row per key")
        header = [c.strip() for c in lines[0].split(",")]
        if len(header) != len(types):
            raise _err(f"the header has {len(header)} columns, expected {len(types)} "
                       f"({len(params)} parameters and the result)", Location(shown, 1, 1))
        for lineno, line in enumerate(lines[1:], start=2):
            if not line.strip() or line.lstrip().startswith("#"):
                continue
            cells = line.split(",")
            if len(cells) != len(types):
                raise _err(f"row has {len(cells)} columns, expected {len(types)}",
                           Location(shown, lineno, 1))
            col = 1
            values = []
            for i, (cell, t) in enumerate(zip(cells, types)):
                v = self._parse_cell(cell, t)
                if v is None or not _in_domain(v, t):
                    what = header[i] or f"column {i + 1}"
                    raise _err(f"{what} = {cell.strip()!r} is outside the domain {t}",
                               Location(shown, lineno, col + len(cell) - len(cell.lstrip())),
                               f"table '{d.name}' declared {t} for this column")
                values.append(v)
                col += len(cell) + 1
            key = tuple(values[:-1])
            if key in rows:
                raise _err(f"key {_fmt(key)} is given twice", Location(shown, lineno, 1),
                           "remove one of the rows")
            rows[key] = values[-1]
        return rows


def _col_ends(col) -> list:
    """The values of a key column that decide whether it fits a domain: the
    ends of a range (domains are intervals), or the values themselves."""
    return [col.lo, col.hi] if isinstance(col, Span) else list(col)
