"""User-facing errors. Every error the CLI reports is one of these: one line, exit code 2."""
from __future__ import annotations

from dataclasses import dataclass


@dataclass
class Location:
    """A position in a user file (1-based line and column)."""

    file: str
    line: int
    col: int

    def __str__(self) -> str:
        return f"{self.file}:{self.line}:{self.col}"


class BtmError(Exception):
    """An error in what the user gave us (model, formula, option). Exit code 2."""

    def __init__(self, message: str, loc: Location | None = None, hint: str | None = None):
        super().__init__(message)
        self.message = message
        self.loc = loc
        self.hint = hint

    def one_line(self) -> str:
        where = f"{self.loc}: " if self.loc else ""
        hint = f" ({self.hint})" if self.hint else ""
        return f"{where}error: {self.message}{hint}"


class EngineError(BtmError):
    """The model checker is missing, crashed, timed out or printed something we cannot read.

    `partial` holds the property results obtained before the fault.
    """

    def __init__(self, message: str, partial: list | None = None, hint: str | None = None):
        super().__init__(message, None, hint)
        self.partial = list(partial or [])


class InternalError(Exception):
    """A bug in btm-verify itself (e.g. a counterexample the interpreter does not confirm)."""
