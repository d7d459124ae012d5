"""Errors of the DEC front end: the parser, the loader and the checker."""

from __future__ import annotations

from seecer.errors import SeecerError


class DecSyntaxError(SeecerError):
    """The text of a `.e` file does not follow the grammar."""


class DecSemanticError(SeecerError):
    """Well-formed text that is not a valid domain (undeclared symbol, sort clash, ...)."""


class LoadError(SeecerError):
    """A `load` that cannot be resolved, read, or that forms a cycle."""
