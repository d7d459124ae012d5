"""The ground floor: source positions and the located error every bad input raises.

Every bad input is reported as `file:line:col: message`. This module imports nothing
from seecer, so every package may import it; the errors of one front end live with it
(`seecer.dec.errors`, `seecer.cpl.errors`).
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Span:
    """A position in a source file (1-based line and column)."""

    file: str
    line: int
    column: int

    def __str__(self) -> str:
        return f"{self.file}:{self.line}:{self.column}"


NO_SPAN = Span("<builtin>", 0, 0)


class SeecerError(Exception):
    """A user-facing error with an optional source position; the CLI exits 2 on it."""

    def __init__(self, message: str, span: Span | None = None) -> None:
        super().__init__(message)
        self.message = message
        self.span = span

    def __str__(self) -> str:
        if self.span is None:
            return self.message
        return f"{self.span}: {self.message}"
