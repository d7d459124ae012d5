"""Common Lisp reader: text to forms with 1-based line:column spans.

Supports lists, symbols (upper-cased, optional `pkg:` / `pkg::` prefix kept apart,
`|...|` escapes kept verbatim), keywords, integers, ratios, decimals (read as exact
fractions), strings, `'x`, `` `x ``, `,x`, `,@x`, `#'x`, `;` comments and nested `#| |#`.
Dotted pairs and other `#` syntax are rejected with a located `CplError`.
"""

from __future__ import annotations

import re
from fractions import Fraction
from pathlib import Path

from seecer.cpl.errors import CplError
from seecer.cpl.forms import (
    FUNCTION,
    QUASIQUOTE,
    QUOTE,
    UNQUOTE,
    UNQUOTE_SPLICING,
    Form,
    Keyword,
    Number,
    SList,
    String,
    Symbol,
)
from seecer.dec.syntax import Span

_INT = re.compile(r"[+-]?\d+\.?")
_RATIO = re.compile(r"[+-]?\d+/\d+")
_DECIMAL = re.compile(r"[+-]?(\d+\.\d*|\.\d+|\d+)([eEdDfFsSlL][+-]?\d+)?")
_TERMINATORS = set("()'`,\";") | set(" \t\n\r\f\v")
_PREFIXES = {"'": QUOTE, "`": QUASIQUOTE, ",": UNQUOTE, ",@": UNQUOTE_SPLICING, "#'": FUNCTION}


def read_text(text: str, path: str = "<string>") -> list[Form]:
    """Read every top-level form of `text`; `path` names the file in spans."""
    return _Reader(text, path).read_all()


def read_file(path: str | Path) -> list[Form]:
    """Read every top-level form of the file at `path`."""
    try:
        text = Path(path).read_text(encoding="utf-8")
    except OSError as exc:
        raise CplError(f"cannot read {path}: {exc.strerror}") from exc
    return read_text(text, str(path))


class _Reader:
    """A cursor over the text that tracks line and column."""

    def __init__(self, text: str, path: str) -> None:
        self.text = text
        self.path = path
        self.pos = 0
        self.line = 1
        self.col = 1

    # -- cursor
    def span(self) -> Span:
        return Span(self.path, self.line, self.col)

    def peek(self, offset: int = 0) -> str:
        i = self.pos + offset
        return self.text[i] if i < len(self.text) else ""

    def advance(self, n: int = 1) -> None:
        for _ in range(n):
            if self.text[self.pos] == "\n":
                self.line += 1
                self.col = 1
            else:
                self.col += 1
            self.pos += 1

    def at_end(self) -> bool:
        return self.pos >= len(self.text)

    # -- layout
    def skip_layout(self) -> None:
        """Skip whitespace, line comments and (nested) block comments."""
        while not self.at_end():
            c = self.peek()
            if c.isspace():
                self.advance()
            elif c == ";":
                while not self.at_end() and self.peek() != "\n":
                    self.advance()
            elif c == "#" and self.peek(1) == "|":
                self.skip_block_comment()
            else:
                return

    def skip_block_comment(self) -> None:
        start = self.span()
        self.advance(2)
        depth = 1
        while depth:
            if self.at_end():
                raise CplError("unterminated block comment '#|'", start)
            if self.peek() == "|" and self.peek(1) == "#":
                depth -= 1
                self.advance(2)
            elif self.peek() == "#" and self.peek(1) == "|":
                depth += 1
                self.advance(2)
            else:
                self.advance()

    # -- forms
    def read_all(self) -> list[Form]:
        forms: list[Form] = []
        while True:
            self.skip_layout()
            if self.at_end():
                return forms
            if self.peek() == ")":
                raise CplError("unbalanced parentheses: unexpected ')'", self.span())
            forms.append(self.read_form())

    def read_form(self) -> Form:
        """Read one form; layout has been skipped and input is not at its end."""
        start = self.span()
        c = self.peek()
        if c == "(":
            return self.read_list()
        if c == ")":
            raise CplError("unbalanced parentheses: unexpected ')'", start)
        if c == '"':
            return self.read_string()
        prefix = self.peek() + self.peek(1)
        if prefix in (",@", "#'"):
            self.advance(2)
            return self.read_prefixed(_PREFIXES[prefix], prefix, start)
        if c in "'`,":
            self.advance()
            return self.read_prefixed(_PREFIXES[c], c, start)
        if c == "#":
            raise CplError(f"unsupported reader syntax '#{self.peek(1)}'", start)
        return self.read_atom()

    def read_prefixed(self, head: str, text: str, start: Span) -> Form:
        self.skip_layout()
        if self.at_end() or self.peek() == ")":
            raise CplError(f"'{text}' is not followed by a form", start)
        inner = self.read_form()
        return SList((Symbol(head, None, start), inner), start)

    def read_list(self) -> SList:
        start = self.span()
        self.advance()
        items: list[Form] = []
        while True:
            self.skip_layout()
            if self.at_end():
                raise CplError("unbalanced parentheses: '(' is never closed", start)
            if self.peek() == ")":
                self.advance()
                return SList(tuple(items), start)
            if self.peek() == "." and self.peek(1) in _TERMINATORS | {""}:
                raise CplError("dotted pairs are not supported", self.span())
            items.append(self.read_form())

    def read_string(self) -> String:
        start = self.span()
        self.advance()
        chars: list[str] = []
        while True:
            if self.at_end():
                raise CplError("unterminated string", start)
            c = self.peek()
            if c == '"':
                self.advance()
                return String("".join(chars), start)
            if c == "\\":
                self.advance()
                if self.at_end():
                    raise CplError("unterminated string", start)
                c = self.peek()
            chars.append(c)
            self.advance()

    def read_atom(self) -> Form:
        start = self.span()
        raw: list[str] = []  # the token as written
        norm: list[str] = []  # upper-cased outside |...|
        while not self.at_end() and self.peek() not in _TERMINATORS:
            c = self.peek()
            if c == "|":
                bar = self.span()
                self.advance()
                while self.peek() != "|":
                    if self.at_end():
                        raise CplError("unterminated '|' in symbol", bar)
                    raw.append(self.peek())
                    norm.append(self.peek())
                    self.advance()
                self.advance()
                continue
            raw.append(c)
            norm.append(c.upper())
            self.advance()
        return _atom("".join(raw), "".join(norm), start)


def _atom(raw: str, norm: str, span: Span) -> Form:
    """Classify a token as a number, keyword or (package-qualified) symbol."""
    if "|" not in raw:
        number = _number(raw)
        if number is not None:
            return Number(number, raw, span)
    if norm.startswith(":"):
        name = norm[1:]
        if not name or ":" in name:
            raise CplError(f"malformed keyword '{raw}'", span)
        return Keyword(name, span)
    if ":" in norm:
        package, _, name = norm.partition(":")
        if name.startswith(":"):
            name = name[1:]
        if not package or not name or ":" in name:
            raise CplError(f"malformed package-qualified symbol '{raw}'", span)
        if package == "KEYWORD":
            return Keyword(name, span)
        return Symbol(name, package, span)
    return Symbol(norm, None, span)


def _number(token: str) -> int | Fraction | None:
    if _INT.fullmatch(token):
        return int(token.rstrip("."))
    if _RATIO.fullmatch(token):
        num, den = token.split("/")
        if int(den) == 0:
            return None
        return Fraction(int(num), int(den))
    if _DECIMAL.fullmatch(token):
        return Fraction(re.sub(r"[dDfFsSlL]", "e", token))
    return None
