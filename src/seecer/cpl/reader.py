"""Common Lisp reader: text to forms with 1-based line:column spans.

Reads the syntax CRAM code uses: lists and dotted lists, symbols (upper-cased,
`pkg:sym` / `pkg::sym` prefixes kept apart, `|...|` escapes kept verbatim, `#:sym`
uninterned), keywords, integers (also `#x`, `#o`, `#b`), ratios, decimals (read as exact
fractions: `1.0d0` is 1), strings with `\\` escapes, characters `#\\a` (read as
one-character strings), vectors `#(...)` (read as quoted lists), pathnames `#p"..."`
(read as strings), `'x`, `` `x ``, `,x`, `,@x`, `#'x`, `;` comments, nested `#| |#`, and
the reader conditionals `#+` / `#-` with feature expressions (`and`, `or`, `not`).

The reader is iterative (an explicit stack), so deep nesting costs no Python recursion;
nesting deeper than `MAX_DEPTH` is a located error, since the passes after the reader
recurse over forms.  `#.` (read-time evaluation) is never evaluated: it is a located
error.  Bytes that are not UTF-8 are a located error at the first bad byte.
"""

from __future__ import annotations

import re
from collections.abc import Iterable
from dataclasses import dataclass, field
from fractions import Fraction
from pathlib import Path

from seecer.cpl.errors import CplError
from seecer.cpl.forms import (
    FUNCTION,
    QUASIQUOTE,
    QUOTE,
    UNINTERNED,
    UNQUOTE,
    UNQUOTE_SPLICING,
    Form,
    Keyword,
    Number,
    SList,
    String,
    Symbol,
)
from seecer.errors import Span
from seecer.source import SourceError, read_source

#: The features of SBCL on Linux (x86-64), as `*features*` holds them (without the colon).
DEFAULT_FEATURES: frozenset[str] = frozenset(
    {"SBCL", "LINUX", "UNIX", "X86-64", "64-BIT", "COMMON-LISP", "ANSI-CL"}
)

#: Deepest nesting of lists (and quote prefixes) accepted.
MAX_DEPTH = 1000
#: Largest decimal exponent accepted (IEEE doubles stop near 1e308).
MAX_EXPONENT = 400
#: Most digits of an integer literal.
MAX_DIGITS = 4000

_INT = re.compile(r"[+-]?\d+\.?")
_RATIO = re.compile(r"[+-]?\d+/\d+")
_DECIMAL = re.compile(r"[+-]?(\d+\.\d*|\.\d+|\d+)([eEdDfFsSlL]([+-]?\d+))?")
_TERMINATORS = set("()'`,\";") | set(" \t\n\r\f\v")
_PREFIXES = {"'": QUOTE, "`": QUASIQUOTE, ",": UNQUOTE, ",@": UNQUOTE_SPLICING, "#'": FUNCTION}
_RADIX = {"X": 16, "O": 8, "B": 2}
_CHAR_NAMES = {
    "SPACE": " ",
    "NEWLINE": "\n",
    "LINEFEED": "\n",
    "TAB": "\t",
    "RETURN": "\r",
    "PAGE": "\f",
    "BACKSPACE": "\b",
    "RUBOUT": "\x7f",
    "NUL": "\0",
    "NULL": "\0",
    "ESCAPE": "\x1b",
}


def read_text(
    text: str, path: str = "<string>", features: Iterable[str] | None = None
) -> list[Form]:
    """Read every top-level form of `text`; `path` names the file in spans.

    `features` are the names (upper-case, no colon) `#+` tests; default SBCL on Linux.
    """
    feats = DEFAULT_FEATURES if features is None else frozenset(f.upper() for f in features)
    return _Reader(text, path, feats).read_all()


def read_file(path: str | Path, features: Iterable[str] | None = None) -> list[Form]:
    """Read every top-level form of the file at `path`."""
    return read_text(decode_file(path), str(path), features)


def decode_file(path: str | Path) -> str:
    """The text of a UTF-8 plan file (`seecer.source.read_source`: special and huge
    files refused unread, a bad byte located at its line and column), with its
    problems as located `CplError`s like every other problem of a plan."""
    try:
        return read_source(path, "the plan")
    except SourceError as exc:
        raise CplError(exc.message, exc.span) from None


def features_with(add: Iterable[str] = (), remove: Iterable[str] = ()) -> frozenset[str]:
    """The default features with `add` added and `remove` removed (`--feature`/`--no-feature`)."""
    norm = [f.upper().lstrip(":") for f in add]
    gone = {f.upper().lstrip(":") for f in remove}
    return (DEFAULT_FEATURES | set(norm)) - gone


@dataclass
class _Frame:
    """An open construct on the reader's stack."""

    kind: str  # "list", "vector", "prefix", "feature" (its form kept) or "skip"
    start: Span
    items: list[Form] = field(default_factory=list)
    head: str = ""  # prefix: the head symbol; feature: "+" or "-"
    text: str = ""  # prefix: as written, for messages
    dot: Span | None = None  # list: where its '.' was
    tail: Form | None = None  # list: the form after '.'
    closed_dot: bool = False  # list: the form after '.' has been read
    feature: Form | None = None  # feature: the expression, once read


class _Reader:
    """A cursor over the text that tracks line and column."""

    def __init__(self, text: str, path: str, features: frozenset[str]) -> None:
        self.text = text
        self.path = path
        self.features = features
        self.pos = 0
        self.line = 1
        self.col = 1
        self.suppress = 0  # inside a form a reader conditional skips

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
            elif c < " " or c == "\x7f":  # a control character outside strings and comments
                raise CplError(f"invalid character U+{ord(c):04X} in the plan text", self.span())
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
        stack: list[_Frame] = []
        while True:
            value = self.step(stack)
            if value is _END:
                return forms
            if value is not _NOTHING:
                assert isinstance(value, Symbol | Keyword | Number | String | SList)
                forms.append(value)

    def step(self, stack: list[_Frame]) -> object:
        """Read until a complete top-level form is delivered (or the text ends)."""
        while True:
            self.skip_layout()
            start = self.span()
            if self.at_end():
                if not stack:
                    return _END
                raise self.unterminated(stack[-1])
            c = self.peek()
            value: object
            if c == ")":
                if not stack or stack[-1].kind not in ("list", "vector"):
                    if stack:
                        raise self.unterminated(stack[-1])
                    raise CplError("unbalanced parentheses: unexpected ')'", start)
                self.advance()
                value = self.close(stack.pop())
            elif c == "(":
                self.push(stack, _Frame("list", start))
                self.advance()
                continue
            elif c == "." and self.peek(1) in _TERMINATORS | {""}:
                self.dot(stack, start)
                continue
            elif c == '"':
                value = self.read_string()
            elif c + self.peek(1) in (",@", "#'"):
                prefix = c + self.peek(1)
                self.advance(2)
                self.push(stack, _Frame("prefix", start, head=_PREFIXES[prefix], text=prefix))
                continue
            elif c in "'`,":
                self.advance()
                self.push(stack, _Frame("prefix", start, head=_PREFIXES[c], text=c))
                continue
            elif c == "#":
                value = self.dispatch(stack, start)
                if value is _NOTHING:
                    continue
            else:
                value = self.read_atom(self.suppressed(stack))
            # deliver the value to the innermost open construct
            while True:
                if not stack:
                    return value
                top = stack[-1]
                if value is _NOTHING:
                    break
                if top.kind == "prefix":
                    stack.pop()
                    assert isinstance(value, Symbol | Keyword | Number | String | SList)
                    value = SList((Symbol(top.head, None, top.start), value), top.start)
                    continue
                if top.kind == "feature":
                    if top.feature is None:
                        assert isinstance(value, Symbol | Keyword | Number | String | SList)
                        top.feature = value
                        keep = self.feature_holds(value) == (top.head == "+")
                        if not keep:
                            top.kind = "skip"
                            self.suppress += 1
                        break
                    stack.pop()  # the kept form goes on to the construct below
                    continue
                if top.kind == "skip":
                    stack.pop()
                    self.suppress -= 1
                    value = _NOTHING
                    if not stack:
                        return _NOTHING
                    break
                assert isinstance(value, Symbol | Keyword | Number | String | SList)
                if top.dot is not None:
                    if top.closed_dot:
                        raise CplError("more than one form after '.' in a dotted list", start)
                    top.tail = value
                    top.closed_dot = True
                else:
                    top.items.append(value)
                break

    def push(self, stack: list[_Frame], frame: _Frame) -> None:
        if len(stack) >= MAX_DEPTH:
            raise CplError(f"forms nested deeper than {MAX_DEPTH} levels", frame.start)
        stack.append(frame)

    def dot(self, stack: list[_Frame], start: Span) -> None:
        top = stack[-1] if stack else None
        if top is None or top.kind != "list" or not top.items or top.dot is not None:
            raise CplError("'.' is only allowed before the last form of a list", start)
        top.dot = start
        self.advance()

    def close(self, frame: _Frame) -> Form:
        if frame.kind == "vector":
            quoted = SList(tuple(frame.items), frame.start)
            return SList((Symbol(QUOTE, None, frame.start), quoted), frame.start)
        if frame.dot is not None:
            if frame.tail is None:
                raise CplError("a form must follow '.' in a dotted list", frame.dot)
            if isinstance(frame.tail, SList):  # (a . (b c)) is (a b c)
                items = tuple(frame.items) + frame.tail.items
                return SList(items, frame.start, frame.tail.tail)
            if isinstance(frame.tail, Symbol) and frame.tail.name == "NIL":
                return SList(tuple(frame.items), frame.start)
            return SList(tuple(frame.items), frame.start, frame.tail)
        return SList(tuple(frame.items), frame.start)

    def unterminated(self, frame: _Frame) -> CplError:
        if frame.kind in ("list", "vector"):
            return CplError("unbalanced parentheses: '(' is never closed", frame.start)
        if frame.kind == "prefix":
            return CplError(f"'{frame.text}' is not followed by a form", frame.start)
        return CplError(f"'#{frame.head}' is not followed by a form", frame.start)

    def dispatch(self, stack: list[_Frame], start: Span) -> object:
        """`#` syntax: returns a form, or _NOTHING after pushing a construct."""
        sub = self.peek(1)
        if sub in "+-" and sub:
            self.advance(2)
            self.push(stack, _Frame("feature", start, head=sub))
            return _NOTHING
        if sub == "(":
            self.advance(2)
            self.push(stack, _Frame("vector", start))
            return _NOTHING
        if sub == "\\":
            return self.read_char(start)
        if sub in ("p", "P") and self.peek(2) == '"':
            self.advance(2)
            return self.read_string(start)
        if sub == ":":
            self.advance(2)
            token = self.read_atom()
            if not isinstance(token, Symbol) or token.package is not None:
                raise CplError("malformed uninterned symbol after '#:'", start)
            return Symbol(token.name, UNINTERNED, start)
        if sub and sub.upper() in _RADIX:
            self.advance(2)
            digits = self.read_token()
            if self.suppressed(stack):
                return Symbol("NIL", None, start)
            try:
                if len(digits) > MAX_DIGITS:
                    raise ValueError(digits)
                return Number(int(digits, _RADIX[sub.upper()]), f"#{sub}{digits}", start)
            except ValueError:
                raise CplError(f"malformed number #{sub}{digits[:40]}", start) from None
        if sub == ".":
            if self.suppressed(stack):
                self.advance(2)
                return _NOTHING
            raise CplError("'#.' (read-time evaluation) is never evaluated by seecer", start)
        shown = sub if sub and not sub.isspace() else ""
        raise CplError(f"unsupported reader syntax '#{shown}'", start)

    def feature_holds(self, expr: Form) -> bool:
        """Evaluate a feature expression; an iterative walk (it may nest deeply)."""
        results: list[bool] = []
        todo: list[tuple[Form, int, str]] = [(expr, 0, "")]
        while todo:
            form, state, op = todo.pop()
            if state == 1:  # combine the operands just evaluated
                n = len(form.items) - 1 if isinstance(form, SList) else 0
                values = results[len(results) - n :] if n else []
                del results[len(results) - n :]
                if op == "AND":
                    results.append(all(values))
                elif op == "OR":
                    results.append(any(values))
                else:
                    results.append(not values[0])
                continue
            if isinstance(form, Symbol | Keyword):
                results.append(form.name in self.features)
                continue
            if isinstance(form, SList) and form.items and form.tail is None:
                head = form.items[0]
                name = head.name if isinstance(head, Symbol | Keyword) else ""
                if name in ("AND", "OR", "NOT"):
                    if name == "NOT" and len(form.items) != 2:
                        raise CplError("feature expression (not X) takes one argument", form.span)
                    todo.append((form, 1, name))
                    for item in form.items[1:]:
                        todo.append((item, 0, ""))
                    continue
            raise CplError("malformed feature expression after '#+'/'#-'", form.span)
        return results[0]

    def read_char(self, start: Span) -> String:
        self.advance(2)
        if self.at_end():
            raise CplError("'#\\' is not followed by a character", start)
        first = self.peek()
        self.advance()
        name = [first]
        while not self.at_end() and self.peek() not in _TERMINATORS:
            name.append(self.peek())
            self.advance()
        if len(name) == 1:
            return String(first, start)
        text = "".join(name)
        if text.upper() in _CHAR_NAMES:
            return String(_CHAR_NAMES[text.upper()], start)
        if text.upper().startswith("U+") or text[:1] in "uU" and _is_hex(text[1:]):
            digits = text[2:] if text.upper().startswith("U+") else text[1:]
            if _is_hex(digits) and int(digits, 16) <= 0x10FFFF:
                return String(chr(int(digits, 16)), start)
        raise CplError(f"unknown character name #\\{text}", start)

    def read_string(self, start: Span | None = None) -> String:
        start = start or self.span()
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

    def read_token(self) -> str:
        """The characters up to the next terminator, as written."""
        chars: list[str] = []
        while not self.at_end() and self.peek() not in _TERMINATORS:
            chars.append(self.peek())
            self.advance()
        return "".join(chars)

    def suppressed(self, stack: list[_Frame]) -> bool:
        """Inside a skipped form, except in a feature expression (read as usual)."""
        if not self.suppress:
            return False
        for frame in reversed(stack):
            if frame.kind == "feature" and frame.feature is None:
                return False
            if frame.kind == "skip":
                return True
        return False

    def read_atom(self, suppressed: bool = False) -> Form:
        start = self.span()
        raw: list[str] = []  # the token as written
        norm: list[str] = []  # upper-cased outside |...| and after '\'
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
                raw.append("|")
                continue
            if c == "\\":
                self.advance()
                if self.at_end():
                    raise CplError("'\\' at the end of the file", start)
                raw.append("|")
                norm.append(self.peek())
                self.advance()
                continue
            raw.append(c)
            norm.append(c.upper())
            self.advance()
        if not raw:
            raise CplError(f"unexpected character {self.peek()!r}", start)
        if suppressed:
            return Symbol("NIL", None, start)  # a skipped form: its tokens mean nothing
        return _atom("".join(raw), "".join(norm), start)


_END = object()
_NOTHING = object()


def _is_hex(text: str) -> bool:
    return bool(text) and all(ch in "0123456789abcdefABCDEF" for ch in text)


def _atom(raw: str, norm: str, span: Span) -> Form:
    """Classify a token as a number, keyword or (package-qualified) symbol."""
    if "|" not in raw:
        number = _number(raw, span)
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


def _number(token: str, span: Span) -> int | Fraction | None:
    if _INT.fullmatch(token):
        digits = token.rstrip(".")
        if len(digits) > MAX_DIGITS:
            raise CplError(f"integer literal longer than {MAX_DIGITS} digits", span)
        return int(digits)
    if _RATIO.fullmatch(token):
        if len(token) > 2 * MAX_DIGITS:
            raise CplError(f"ratio literal longer than {2 * MAX_DIGITS} digits", span)
        num, den = token.split("/")
        if int(den) == 0:
            raise CplError(f"division by zero in the ratio {token}", span)
        return Fraction(int(num), int(den))
    match = _DECIMAL.fullmatch(token)
    if match:
        if len(token) > MAX_DIGITS:
            raise CplError(f"number literal longer than {MAX_DIGITS} characters", span)
        if match.group(3) is not None and abs(int(match.group(3))) > MAX_EXPONENT:
            raise CplError(
                f"the exponent of {token} is out of range (at most {MAX_EXPONENT})", span
            )
        return Fraction(re.sub(r"[dDfFsSlL]", "e", token))
    return None
