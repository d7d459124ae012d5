"""The CPL reader: forms, spans, comments, packages, quoting, numbers, located errors."""

from fractions import Fraction

import pytest

from seecer.cpl.errors import CplError
from seecer.cpl.forms import Keyword, Number, SList, String, Symbol, show
from seecer.cpl.reader import read_file, read_text
from seecer.dec.syntax import Span


def one(text: str):
    (form,) = read_text(text, "t.lisp")
    return form


def test_symbols_are_upper_cased_and_positions_are_one_based() -> None:
    forms = read_text("(defun foo (x)\n  (Bar ?Pos))", "plan.lisp")
    assert len(forms) == 1
    top = forms[0]
    assert isinstance(top, SList)
    assert top.span == Span("plan.lisp", 1, 1)
    assert top.items[0] == Symbol("DEFUN")
    assert top.items[1].span == Span("plan.lisp", 1, 8)
    inner = top.items[3]
    assert isinstance(inner, SList)
    assert inner.span == Span("plan.lisp", 2, 3)
    assert inner.items == (Symbol("BAR"), Symbol("?POS"))
    assert inner.items[1].span == Span("plan.lisp", 2, 8)


def test_keywords_and_package_prefixes() -> None:
    form = one("(exe:perform :left cram-tf::x desig:an keyword:k)")
    head, kw, internal, an, kw2 = form.items
    assert head == Symbol("PERFORM") and head.package == "EXE"
    assert kw == Keyword("LEFT") and isinstance(kw, Keyword)
    assert internal.name == "X" and internal.package == "CRAM-TF"
    assert an.name == "AN" and an.package == "DESIG"
    assert kw2 == Keyword("K")
    assert show(form) == "(EXE:PERFORM :LEFT CRAM-TF:X DESIG:AN :K)"


def test_bar_escape_keeps_case() -> None:
    assert one("|Foo bar|") == Symbol("Foo bar")


def test_comments_line_and_nested_block() -> None:
    forms = read_text("; top\n(a #| x #| nested |# y |# b) ; end\n#|last|# c", "t")
    assert [show(f) for f in forms] == ["(A B)", "C"]
    assert forms[1].span == Span("t", 3, 10)


def test_numbers_exact() -> None:
    items = one("(1 -3 0.8 -0.35 1e3 1/2 +7 1. 2.5d0)").items
    assert [i.value for i in items] == [
        1,
        -3,
        Fraction(4, 5),
        Fraction(-7, 20),
        1000,
        Fraction(1, 2),
        7,
        1,
        Fraction(5, 2),
    ]
    assert all(isinstance(i, Number) for i in items)
    assert items[3].text == "-0.35"
    assert isinstance(items[0].value, int)


def test_symbols_that_look_numeric() -> None:
    assert one("(1+ 1- + - ...)").items == (
        Symbol("1+"),
        Symbol("1-"),
        Symbol("+"),
        Symbol("-"),
        Symbol("..."),
    )


def test_strings_with_escapes() -> None:
    form = one('"say \\"hi\\" \\\\ ok"')
    assert form == String('say "hi" \\ ok')


def test_quote_backquote_unquote_function() -> None:
    assert show(one("'x")) == "(QUOTE X)"
    assert show(one("`(a ,b ,@c)")) == "(QUASIQUOTE (A (UNQUOTE B) (UNQUOTE-SPLICING C)))"
    assert show(one("#'car")) == "(FUNCTION CAR)"
    assert show(one("'()")) == "(QUOTE ())"
    quoted = one("  'x")
    assert quoted.span == Span("t.lisp", 1, 3)
    assert quoted.items[1].span == Span("t.lisp", 1, 4)


@pytest.mark.parametrize(
    ("text", "message", "line", "col"),
    [
        ("(a (b c)\n  (d e)", "'(' is never closed", 1, 1),
        ("(a b))", "unexpected ')'", 1, 6),
        ('(a\n  "abc)', "unterminated string", 2, 3),
        ("x\n #| a #| b |# ", "unterminated block comment", 2, 2),
        ("(a . b)", "dotted pairs", 1, 4),
        ("(#\\a)", "unsupported reader syntax", 1, 2),
        ("(a ')", "not followed by a form", 1, 4),
        ("(foo:bar:baz)", "malformed package-qualified symbol", 1, 2),
    ],
)
def test_errors_are_located(text: str, message: str, line: int, col: int) -> None:
    with pytest.raises(CplError) as info:
        read_text(text, "bad.lisp")
    assert message in info.value.message
    assert info.value.span == Span("bad.lisp", line, col)
    assert str(info.value).startswith(f"bad.lisp:{line}:{col}: ")


def test_read_file(tmp_path) -> None:
    path = tmp_path / "plan.lisp"
    path.write_text("(in-package :demo)\n(defun f () 1)\n", encoding="utf-8")
    forms = read_file(path)
    assert [show(f) for f in forms] == ["(IN-PACKAGE :DEMO)", "(DEFUN F () 1)"]
    assert forms[1].span == Span(str(path), 2, 1)
    with pytest.raises(CplError, match="cannot read"):
        read_file(tmp_path / "missing.lisp")
