"""Located errors: every bad input is reported as `file:line:col: message`."""

from __future__ import annotations

from seecer.dec.syntax import Span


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


class DecSyntaxError(SeecerError):
    """The text of a `.e` file does not follow the grammar."""


class DecSemanticError(SeecerError):
    """Well-formed text that is not a valid domain (undeclared symbol, sort clash, ...)."""


class LoadError(SeecerError):
    """A `load` that cannot be resolved, read, or that forms a cycle."""
