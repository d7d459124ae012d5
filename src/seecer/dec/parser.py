"""Parser of `.e` files (the DEC reasoner 1.0 input language).

A file is split into statements line by line: declarations are one line each,
sentences run up to the next `.` and may span lines.  Declarations are parsed by
hand (they are tiny and line oriented); formulas are parsed with the LALR grammar
in `grammar.lark`.  Every failure is a `DecSyntaxError` with the real file
position; no lark exception escapes.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

from lark import Lark, Token, Transformer
from lark.exceptions import (
    LarkError,
    UnexpectedCharacters,
    UnexpectedInput,
    UnexpectedToken,
    VisitError,
)

from seecer.dec.errors import DecSyntaxError
from seecer.dec.syntax import (
    App,
    Arith,
    Atom,
    Binary,
    Compare,
    CompletionDecl,
    ConstantDecl,
    Formula,
    FormulaStmt,
    Int,
    LoadDecl,
    Name,
    Neg,
    Not,
    OptionDecl,
    Quant,
    RangeDecl,
    SortDecl,
    SourceFile,
    Span,
    Statement,
    SymbolDecl,
    SymbolListDecl,
    Term,
    Var,
)
from seecer.source import SourceError, read_source

__all__ = ["parse_text", "parse_file", "parse_formula", "KEYWORDS"]

SYMBOL_KINDS = ("fluent", "event", "predicate", "function")
LIST_KINDS = ("noninertial", "manualrelease", "mutex", "xor", "ignore")
KEYWORDS = frozenset(
    ("sort", "reified", "range", "option", "load", "completion") + SYMBOL_KINDS + LIST_KINDS
)
PROPERTY_KINDS = ("safety", "goal")

_KEYWORD_START = re.compile(r"([a-z]+)(?=$|[ \t]+[A-Za-z0-9_./~\"'-])")
_CONSTANT_START = re.compile(r"[a-z][a-z0-9]*[ \t]+[A-Z]")
_LABEL = re.compile(r"([A-Z][A-Za-z0-9]*)[ \t]*:")
_PROPERTY = re.compile(r"(safety|goal)[ \t]+([A-Z][A-Za-z0-9]*)[ \t]*:")
_TERM_TYPES = (Var, Name, Int, App, Arith, Neg)


# ---------------------------------------------------------------- source text


@dataclass(frozen=True)
class _Source:
    """The text of one file split into lines with comments blanked out."""

    path: str
    lines: tuple[str, ...]

    @staticmethod
    def of(text: str, path: str) -> _Source:
        """Split `text`; a comment is replaced by spaces so columns stay exact."""
        lines = []
        for raw in text.splitlines():
            cut = raw.find(";")
            lines.append(raw if cut < 0 else raw[:cut] + " " * (len(raw) - cut))
        return _Source(path, tuple(lines))

    def span(self, line: int, col: int) -> Span:
        """Span of 0-based `line` and `col`."""
        return Span(self.path, line + 1, col + 1)


def _is_statement_start(text: str) -> bool:
    """Whether `text` (a line from its first non-blank character) starts a statement.

    Used both at statement boundaries and to detect a sentence missing its '.'.
    A formula never has a lowercase word followed by a space and another word,
    nor an uppercase name followed by ':', so these patterns are unambiguous.
    """
    m = _KEYWORD_START.match(text)
    if m and m.group(1) in KEYWORDS:
        return True
    return bool(_CONSTANT_START.match(text) or _LABEL.match(text))


# ---------------------------------------------------------------- statement splitter


def parse_text(text: str, path: str) -> SourceFile:
    """Parse the text of a `.e` file; `path` is only used in spans."""
    src = _Source.of(text, path)
    statements: list[Statement] = []
    line = 0
    while line < len(src.lines):
        stripped = src.lines[line].lstrip()
        if not stripped:
            line += 1
            continue
        col = len(src.lines[line]) - len(stripped)
        line = _parse_statement(src, line, col, statements)
    return SourceFile(path, tuple(statements))


def parse_file(path: str | Path) -> SourceFile:
    """Read and parse a file (loads are not expanded); unreadable file -> DecSyntaxError."""
    try:
        text = read_source(path)
    except SourceError as exc:
        raise DecSyntaxError(exc.message, exc.span or Span(str(path), 0, 0)) from None
    return parse_text(text, str(path))


def _parse_statement(src: _Source, line: int, col: int, out: list[Statement]) -> int:
    """Parse the statement starting at (line, col); append it and return the next line."""
    rest = src.lines[line][col:]
    m = _KEYWORD_START.match(rest)
    if m and m.group(1) in KEYWORDS:
        out.append(_parse_declaration(src, line, col))
        return line + 1
    if (
        not _PROPERTY.match(rest)
        and _CONSTANT_START.match(rest)
        and not rest.rstrip().endswith(".")
    ):
        out.append(_parse_constant_decl(_Line(src, line, col)))
        return line + 1
    return _parse_sentence(src, line, col, out)


# ---------------------------------------------------------------- sentences


def _parse_sentence(src: _Source, line: int, col: int, out: list[Statement]) -> int:
    """Parse `[Label:] formula.` (or `safety/goal Name: formula.`) starting at (line, col)."""
    start = src.span(line, col)
    text = src.lines[line]
    label: str | None = None
    kind, name = "axiom", None
    prop = _PROPERTY.match(text, col)
    lab = _LABEL.match(text, col)
    if prop:
        kind, name, col = prop.group(1), prop.group(2), prop.end()
    elif lab:
        label, col = lab.group(1), lab.end()
    end_line, end_col = _find_period(src, line, col, start)
    body = "\n".join(_slice_lines(src, line, col, end_line, end_col))
    formula = parse_formula(body, src.path, line + 1, col + 1, src.span(end_line, end_col))
    out.append(FormulaStmt(formula, label, start, kind=kind, name=name))
    after = src.lines[end_line][end_col + 1 :]
    if after.strip():
        # Another sentence on the same line: parse it from its own column.
        next_col = end_col + 1 + len(after) - len(after.lstrip())
        return _parse_statement(src, end_line, next_col, out)
    return end_line + 1


def _find_period(src: _Source, line: int, col: int, start: Span) -> tuple[int, int]:
    """Position of the '.' ending the sentence that starts at (line, col)."""
    last = (line, col)
    first = True
    while line < len(src.lines):
        text = src.lines[line]
        if not first:
            stripped = text.lstrip()
            if stripped and _is_statement_start(stripped):
                raise DecSyntaxError("sentence does not end with '.'", src.span(*last))
            col = 0
        dot = text.find(".", col)
        if dot >= 0:
            return line, dot
        if text[col:].strip():
            last = (line, len(text.rstrip()))
        first = False
        line += 1
    raise DecSyntaxError("unexpected end of file inside a sentence (missing '.')", start)


def _slice_lines(src: _Source, line: int, col: int, end_line: int, end_col: int) -> list[str]:
    """The text from (line, col) to just before (end_line, end_col)."""
    if line == end_line:
        return [src.lines[line][col:end_col]]
    middle = list(src.lines[line + 1 : end_line])
    return [src.lines[line][col:], *middle, src.lines[end_line][:end_col]]


# ---------------------------------------------------------------- formulas


@lru_cache(maxsize=1)
def _lark() -> Lark:
    """The LALR formula parser, built once."""
    grammar = (Path(__file__).parent / "grammar.lark").read_text(encoding="utf-8")
    # cache=True stores the built tables in the temp directory: start-up in ms.
    return Lark(grammar, parser="lalr", maybe_placeholders=True, cache=True)


def parse_formula(
    text: str, path: str = "<string>", line: int = 1, column: int = 1, end: Span | None = None
) -> Formula:
    """Parse one formula (no label, no final '.') whose text starts at (line, column).

    `end` is the span reported when the text ends too early (the sentence's '.').
    """
    pos = _Offset(path, line, column)
    _check_nesting(text, pos)
    try:
        tree = _lark().parse(text)
    except UnexpectedInput as exc:
        raise _syntax_error(exc, pos, end) from None
    except LarkError as exc:  # pragma: no cover - defensive
        raise DecSyntaxError(f"cannot parse formula: {exc}", pos.span(1, 1)) from None
    try:
        return _as_formula(_Build(pos).transform(tree))
    except VisitError as exc:
        if isinstance(exc.orig_exc, DecSyntaxError):
            raise exc.orig_exc from None
        raise  # pragma: no cover - a bug in the transformer


MAX_NESTING = 200
"""The deepest formula accepted: brackets, `!`, unary `-` and quantifiers nested inside
each other (the DEC reasoner's corpus nests at most 7). Deeper text is refused before
lark sees it, since parsing, checking and grounding all walk the tree recursively
(100,000 levels ran out of stack; 30,000 took seconds to parse)."""

_OPENERS = {"(": ")", "[": "]", "{": "}"}
_BINARY_START = frozenset("&|<>=+*/%,")


def _check_nesting(text: str, pos: _Offset) -> None:
    """Refuse a formula nested deeper than MAX_NESTING, at the first too-deep place.

    The depth is that of the formula tree without chains of binary operators (a long
    conjunction is flat text): per bracket level, the `!`/`-` since the level's last
    binary operator and the quantifiers before the point (a quantifier's body extends
    to the right, so `[a] P & [b] Q` nests). One pass, no recursion.
    """
    stack: list[tuple[int, int, int]] = []  # the enclosing levels' (base, unary, quants)
    base = unary = quants = 0
    line, col = 1, 0
    prev = ""  # the last non-blank character
    for i, ch in enumerate(text):
        if ch == "\n":
            line, col = line + 1, 0
            continue
        col += 1
        if ch in " \t\r\f":
            continue
        if ch in _OPENERS:
            stack.append((base, unary, quants))
            base, unary, quants = base + unary + quants + 1, 0, 0
        elif ch in ")]}":
            if stack:
                base, unary, quants = stack.pop()
            if ch != ")":
                quants += 1  # the quantifier's body follows
        elif ch == "!" and text[i + 1 : i + 2] != "=":
            unary += 1
        elif ch == "-" and text[i + 1 : i + 2] != ">" and (not prev or prev in "([{!&|<>=+-*/%,"):
            unary += 1
        elif ch in _BINARY_START or ch == "-":
            unary = 0
        prev = ch
        if base + unary + quants > MAX_NESTING:
            raise DecSyntaxError(
                f"formula nested more than {MAX_NESTING} deep (brackets, '!', '-' and "
                "quantifiers inside each other)",
                pos.span(line, col),
            )


@dataclass(frozen=True)
class _Offset:
    """Maps lark positions, relative to a formula text, to real file spans."""

    path: str
    line: int
    column: int

    def span(self, line: int, column: int) -> Span:
        col = column + self.column - 1 if line == 1 else column
        return Span(self.path, line + self.line - 1, col)

    def of(self, tok: Token) -> Span:
        return self.span(tok.line or 1, tok.column or 1)


_IMPLICATIONS = ("->", "<->")
_OPERATORS = frozenset(("IFF", "IMPLIES", "OR", "AND", "CMPOP", "ADDOP", "MINUS", "MULOP"))
_CLOSERS = {"RPAR": "')'", "RSQB": "']'", "RBRACE": "'}'", "COMMA": "','", "LPAR": "'('"}


def _expected(names: set[str]) -> str:
    """Describe what the parser expected, in user terms."""
    if "NOT" in names or "LSQB" in names:
        return "a formula"
    if "NAME" in names or "INT" in names:
        return "a term"
    words = ["an operator"] if names & _OPERATORS else []
    words += sorted(_CLOSERS[n] for n in names if n in _CLOSERS)
    if "VAR" in names:
        words.append("a variable")
    if "$END" in names:
        words.append("'.'")
    if not words:
        return "nothing"
    return words[0] if len(words) == 1 else ", ".join(words[:-1]) + " or " + words[-1]


def _syntax_error(exc: UnexpectedInput, pos: _Offset, end: Span | None) -> DecSyntaxError:
    """Turn a lark error into a located DecSyntaxError."""
    if isinstance(exc, UnexpectedToken):
        tok = exc.token
        expected = _expected(set(exc.expected))
        if tok.type == "$END":
            where = end or pos.span(exc.line or 1, exc.column or 1)
            return DecSyntaxError(f"unexpected '.', expected {expected}", where)
        return DecSyntaxError(f"unexpected '{tok}', expected {expected}", pos.of(tok))
    if isinstance(exc, UnexpectedCharacters):
        return DecSyntaxError(f"unexpected character {exc.char!r}", pos.span(exc.line, exc.column))
    return DecSyntaxError("syntax error", pos.span(exc.line or 1, exc.column or 1))


def _as_formula(node: object) -> Formula:
    """A node in formula position: applications and names become atoms."""
    if isinstance(node, App):
        return Atom(node.name, node.args, node.span)
    if isinstance(node, Name):
        return Atom(node.name, (), node.span)
    if isinstance(node, _TERM_TYPES):
        raise DecSyntaxError("expected a formula, found a term", node.span)
    assert isinstance(node, (Atom, Compare, Not, Binary, Quant))
    return node


def _as_term(node: object) -> Term:
    """A node in term position: anything but an application, name, number or arithmetic fails."""
    if isinstance(node, _TERM_TYPES):
        return node
    span = getattr(node, "span", None)
    raise DecSyntaxError("expected a term, found a formula", span)


class _Build(Transformer):
    """Builds syntax nodes bottom up, converting operands to terms or formulas by position."""

    def __init__(self, pos: _Offset) -> None:
        super().__init__(visit_tokens=False)
        self.pos = pos
        # Nodes written in parentheses (by identity), so that `(A -> B) -> C` is no chain.
        self.parenthesised: set[int] = set()

    def binary(self, items: list) -> Binary:
        left, op, right = items
        left_f = _as_formula(left)
        chain = (
            str(op) in _IMPLICATIONS
            and isinstance(left_f, Binary)
            and left_f.op in _IMPLICATIONS
            and id(left_f) not in self.parenthesised
        )
        return Binary(str(op), left_f, _as_formula(right), left_f.span, chain=chain)

    def not_(self, items: list) -> Not:
        return Not(_as_formula(items[1]), self.pos.of(items[0]))

    def forall(self, items: list) -> Quant:
        return self._quant("forall", items)

    def exists(self, items: list) -> Quant:
        return self._quant("exists", items)

    def _quant(self, kind: str, items: list) -> Quant:
        opener, variables, _closer, body = items
        return Quant(kind, variables, _as_formula(body), self.pos.of(opener))

    def vars(self, items: list) -> tuple[Var, ...]:
        return tuple(Var(str(t), self.pos.of(t)) for t in items if t.type == "VAR")

    def compare(self, items: list) -> Compare:
        left, op, right = items
        left_t = _as_term(left)
        return Compare(str(op), left_t, _as_term(right), left_t.span)

    def arith(self, items: list) -> Arith:
        left, op, right = items
        left_t = _as_term(left)
        return Arith(str(op), left_t, _as_term(right), left_t.span)

    def negate(self, items: list) -> Term:
        operand = _as_term(items[1])
        span = self.pos.of(items[0])
        if isinstance(operand, Int) and operand.value >= 0:
            return Int(-operand.value, span)  # fold `-3` into a literal
        return Neg(operand, span)

    def app(self, items: list) -> App:
        name, _lpar, args, _rpar = items
        return App(str(name), args or (), self.pos.of(name))

    def args(self, items: list) -> tuple[Term, ...]:
        return tuple(_as_term(x) for x in items if not isinstance(x, Token))

    def name(self, items: list) -> Name:
        return Name(str(items[0]), self.pos.of(items[0]))

    def var(self, items: list) -> Var:
        return Var(str(items[0]), self.pos.of(items[0]))

    def int_(self, items: list) -> Int:
        span = self.pos.of(items[0])
        return Int(_int(str(items[0]), span), span)

    def paren(self, items: list) -> object:
        self.parenthesised.add(id(items[1]))
        return items[1]

    def __default__(self, data: str, children: list, meta: object) -> object:
        raise DecSyntaxError(f"internal: unknown rule {data}")  # pragma: no cover


# ---------------------------------------------------------------- declarations

_DECL_TOKEN = re.compile(
    r"(?P<ws>[ \t]+)|(?P<int>-?[0-9]+)|(?P<lower>[a-z][A-Za-z0-9]*)"
    r"|(?P<upper>[A-Z][A-Za-z0-9]*)|(?P<punct>[(),:])"
)


@dataclass
class _Tok:
    kind: str  # int, lower, upper, punct, eol
    text: str
    span: Span


class _Line:
    """A cursor over the tokens of one declaration line."""

    def __init__(self, src: _Source, line: int, col: int) -> None:
        self.src, self.line, self.col = src, line, col
        self.text = src.lines[line]
        self.toks = self._tokenize(col)
        self.i = 0

    def _tokenize(self, col: int) -> list[_Tok]:
        toks: list[_Tok] = []
        pos = col
        while pos < len(self.text):
            m = _DECL_TOKEN.match(self.text, pos)
            if not m:
                toks.append(_Tok("bad", self.text[pos], self.src.span(self.line, pos)))
                break
            if m.lastgroup != "ws":
                toks.append(_Tok(str(m.lastgroup), m.group(), self.src.span(self.line, pos)))
            pos = m.end()
        end = len(self.text.rstrip())
        toks.append(_Tok("eol", "", self.src.span(self.line, end)))
        return toks

    @property
    def start(self) -> Span:
        return self.src.span(self.line, self.col)

    def peek(self) -> _Tok:
        return self.toks[self.i]

    def next(self) -> _Tok:
        tok = self.toks[self.i]
        if tok.kind != "eol":
            self.i += 1
        return tok

    def accept(self, text: str) -> bool:
        if self.peek().kind == "punct" and self.peek().text == text:
            self.i += 1
            return True
        return False

    def expect(self, kind: str, what: str) -> _Tok:
        tok = self.peek()
        if tok.kind != kind:
            raise self.error(tok, what)
        return self.next()

    def expect_punct(self, text: str) -> _Tok:
        tok = self.peek()
        if not self.accept(text):
            raise self.error(tok, f"'{text}'")
        return tok

    def end(self) -> None:
        if self.peek().kind != "eol":
            raise self.error(self.peek(), "end of line")

    def rest(self) -> tuple[str, Span]:
        """The raw rest of the line (for option values and load paths)."""
        tok = self.peek()
        if tok.kind == "eol":
            return "", tok.span
        return self.text[tok.span.column - 1 :].strip(), tok.span

    @staticmethod
    def error(tok: _Tok, what: str) -> DecSyntaxError:
        found = "end of line" if tok.kind == "eol" else f"'{tok.text}'"
        return DecSyntaxError(f"unexpected {found}, expected {what}", tok.span)


def _parse_declaration(src: _Source, line: int, col: int) -> Statement:
    """Parse a keyword declaration line."""
    cur = _Line(src, line, col)
    keyword = cur.next().text
    if keyword in ("sort", "reified"):
        return _parse_sort(cur, keyword == "reified")
    if keyword in SYMBOL_KINDS:
        return _parse_symbol(cur, keyword)
    if keyword in LIST_KINDS:
        return SymbolListDecl(keyword, _upper_list(cur), cur.start)
    return _SIMPLE_DECLS[keyword](cur)


def _parse_sort(cur: _Line, reified: bool) -> SortDecl:
    """`sort a, b[: parent]` or `reified sort a`."""
    if reified:
        tok = cur.peek()
        if cur.next().text != "sort":
            raise cur.error(tok, "'sort'")
    names = _lower_list(cur, "a sort name")
    parent_tok = cur.expect("lower", "a sort name") if cur.accept(":") else None
    cur.end()
    return SortDecl(
        names,
        parent_tok.text if parent_tok else None,
        reified,
        cur.start,
        parent_tok.span if parent_tok else None,
    )


def _parse_symbol(cur: _Line, kind: str) -> SymbolDecl:
    """`fluent F(s1, ...)`, `event E`, `function F(s1, ...): s`."""
    name = cur.expect("upper", f"a {kind} name (uppercase)").text
    sorts, spans = _sort_args(cur)
    result = None
    result_span = None
    if kind == "function":
        cur.expect_punct(":")
        tok = cur.expect("lower", "the result sort")
        result, result_span = tok.text, tok.span
    cur.end()
    return SymbolDecl(kind, name, sorts, result, cur.start, spans, result_span)


def _sort_args(cur: _Line) -> tuple[tuple[str, ...], tuple[Span, ...]]:
    """An optional `(s1, ..., sn)` list of argument sorts."""
    if not cur.accept("("):
        return (), ()
    toks: list[_Tok] = []
    if not cur.accept(")"):
        toks.append(cur.expect("lower", "a sort name"))
        while cur.accept(","):
            toks.append(cur.expect("lower", "a sort name"))
        cur.expect_punct(")")
    return tuple(t.text for t in toks), tuple(t.span for t in toks)


def _lower_list(cur: _Line, what: str) -> tuple[str, ...]:
    names = [cur.expect("lower", what).text]
    while cur.accept(","):
        names.append(cur.expect("lower", what).text)
    return tuple(names)


def _upper_list(cur: _Line) -> tuple[str, ...]:
    names = [cur.expect("upper", "a symbol name").text]
    while cur.accept(","):
        names.append(cur.expect("upper", "a symbol name").text)
    cur.end()
    return tuple(names)


def _parse_constant_decl(cur: _Line) -> ConstantDecl:
    """`agent James, Jessie` or `belief BOn(object,surface), BSatiated(agent)`."""
    sort = cur.next().text
    entries = []
    while True:
        tok = cur.expect("upper", "a constant name (uppercase)")
        sorts, _spans = _sort_args(cur)
        entries.append((tok.text, sorts, tok.span))
        if not cur.accept(","):
            break
    cur.end()
    return ConstantDecl(sort, tuple(entries), cur.start)


MAX_INT_DIGITS = 18
"""Integer literals have at most 18 digits (below 10**18): far beyond any time, range or
table value (the DEC reasoner's own integers are machine integers), and sums and
products of such literals stay printable."""


def _int(text: str, span: Span) -> int:
    """The value of an integer literal, refused when it has too many digits."""
    digits = len(text.lstrip("-"))
    if digits > MAX_INT_DIGITS:
        raise DecSyntaxError(
            f"integer literal with {digits} digits (at most {MAX_INT_DIGITS})", span
        )
    return int(text)


def _parse_range(cur: _Line) -> RangeDecl:
    sort = cur.expect("lower", "a sort name").text
    low_tok = cur.expect("int", "an integer")
    low = _int(low_tok.text, low_tok.span)
    high_tok = cur.expect("int", "an integer")
    high = _int(high_tok.text, high_tok.span)
    cur.end()
    return RangeDecl(sort, low, high, cur.start)


def _parse_option(cur: _Line) -> OptionDecl:
    name = cur.expect("lower", "an option name").text
    value, span = cur.rest()
    if not value:
        raise DecSyntaxError(f"option '{name}' has no value", span)
    return OptionDecl(name, value, cur.start)


def _parse_load(cur: _Line) -> LoadDecl:
    path, span = cur.rest()
    if not path:
        raise DecSyntaxError("load needs a file name", span)
    return LoadDecl(path, cur.start)


def _parse_completion(cur: _Line) -> CompletionDecl:
    first = cur.expect("upper", "a label or predicate name").text
    if cur.peek().kind == "upper":
        pred = cur.next().text
        cur.end()
        return CompletionDecl(first, pred, cur.start)
    cur.end()
    return CompletionDecl(None, first, cur.start)


_SIMPLE_DECLS = {
    "range": _parse_range,
    "option": _parse_option,
    "load": _parse_load,
    "completion": _parse_completion,
}
