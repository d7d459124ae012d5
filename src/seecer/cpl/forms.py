"""Data model of the reader: Common Lisp forms with source positions.

The reader knows nothing of meaning; these are plain data.  Spans never take part in
equality, and neither does a symbol's package (packages are kept but ignored for meaning),
so `Symbol("X")` equals `cl-transforms:x` read from a file.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction

from seecer.errors import NO_SPAN, Span


@dataclass(frozen=True)
class Symbol:
    """A symbol, upper-cased like the Common Lisp reader does; `package` is the prefix if any."""

    name: str
    package: str | None = field(default=None, compare=False)
    span: Span = field(default=NO_SPAN, compare=False)

    def __str__(self) -> str:
        return self.name


@dataclass(frozen=True)
class Keyword:
    """A keyword: `:left` is `Keyword("LEFT")`."""

    name: str
    span: Span = field(default=NO_SPAN, compare=False)

    def __str__(self) -> str:
        return f":{self.name}"


@dataclass(frozen=True)
class Number:
    """An integer, ratio or decimal literal; decimals are read as exact fractions."""

    value: int | Fraction
    text: str = field(default="", compare=False)
    span: Span = field(default=NO_SPAN, compare=False)


@dataclass(frozen=True)
class String:
    """A string literal (escapes already resolved)."""

    value: str
    span: Span = field(default=NO_SPAN, compare=False)


@dataclass(frozen=True)
class SList:
    """A list `(a b c)`, or a dotted list `(a b . c)` when `tail` is set; quote forms are
    lists headed by QUOTE, QUASIQUOTE, ..."""

    items: tuple[Form, ...]
    span: Span = field(default=NO_SPAN, compare=False)
    tail: Form | None = None


Form = Symbol | Keyword | Number | String | SList

QUOTE = "QUOTE"
QUASIQUOTE = "QUASIQUOTE"
UNQUOTE = "UNQUOTE"
UNQUOTE_SPLICING = "UNQUOTE-SPLICING"
FUNCTION = "FUNCTION"
#: the `package` of a symbol read as `#:name`
UNINTERNED = "#"


def head_name(form: Form) -> str | None:
    """The name of the head symbol of a non-empty list, else None."""
    if isinstance(form, SList) and form.items and isinstance(form.items[0], Symbol):
        return form.items[0].name
    return None


def show(form: Form, limit: int = 60) -> str:
    """A short printed representation of a form, for error messages."""
    text = _show(form)
    return text if len(text) <= limit else text[: limit - 3] + "..."


def _show(form: Form) -> str:
    if isinstance(form, Symbol):
        if form.package == UNINTERNED:
            return f"#:{form.name}"
        return form.name if form.package is None else f"{form.package}:{form.name}"
    if isinstance(form, Keyword):
        return f":{form.name}"
    if isinstance(form, Number):
        return form.text or str(form.value)
    if isinstance(form, String):
        return '"' + form.value.replace("\\", "\\\\").replace('"', '\\"') + '"'
    tail = "" if form.tail is None else " . " + _show(form.tail)
    return "(" + " ".join(_show(item) for item in form.items) + tail + ")"
