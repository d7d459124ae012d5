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
        ("(a . b c)", "more than one form after '.'", 1, 8),
        ("(. b)", "'.' is only allowed", 1, 2),
        ("(a .)", "a form must follow '.'", 1, 4),
        ("(#1=a)", "unsupported reader syntax '#1'", 1, 2),
        ("(f #.(error))", "'#.' (read-time evaluation) is never evaluated", 1, 4),
        ("#+sbcl", "'#+' is not followed by a form", 1, 1),
        ("#+(:foo x) y", "malformed feature expression", 1, 3),
        ("(#\\nosuchname)", "unknown character name", 1, 2),
        ("(1e999999999)", "exponent of 1e999999999 is out of range", 1, 2),
        ("(1/0)", "division by zero", 1, 2),
        ("(" + "9" * 5000 + ")", "longer than 4000 digits", 1, 2),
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


def test_reader_conditionals_use_sbcl_linux_features() -> None:
    text = "(list #+sbcl a #-sbcl b #+(and linux (not windows)) c #+(or ccl allegro) d #-x86-64 e)"
    assert show(one(text)) == "(LIST A C)"
    # a skipped form may hold anything a suppressed read ignores: packages, #., numbers
    assert show(one("(x #+nothing (no-such-pkg::f #.(boom) 1e99999) y)")) == "(X Y)"
    # a conditional at top level that is false produces no form at all
    assert read_text("#+the-stuff-below-is-disabled\n(defun f () 1)\n", "t") == []
    # nested conditionals: the inner one consumes its form inside the skipped one
    assert show(one("(#-sbcl #-sbcl a b c)")) == "(C)"
    assert show(one("'#+sbcl x")) == "(QUOTE X)"


def test_features_can_be_added_and_removed() -> None:
    from seecer.cpl.reader import features_with

    features = features_with(add=[":ros"], remove=["sbcl"])
    assert "ROS" in features and "SBCL" not in features and "LINUX" in features
    assert show(read_text("(#+ros a #+sbcl b #-sbcl c)", "t", features)[0]) == "(A C)"


def test_dotted_pairs() -> None:
    pair = one('(:cup . "red")')
    assert pair.items == (Keyword("CUP"),) and pair.tail == String("red")
    assert show(pair) == '(:CUP . "red")'
    assert show(one("(a b . c)")) == "(A B . C)"
    assert one("(a . (b c))") == one("(a b c)")
    assert one("(a . nil)") == one("(a)")
    assert one("(a . b)") != one("(a b)")


def test_sharp_syntax() -> None:
    assert one("#\\a") == String("a")
    assert one("#\\Space") == String(" ")
    assert one("#\\(") == String("(")
    assert show(one("#(1 2 a)")) == "(QUOTE (1 2 A))"
    assert one('#p"/tmp/x.lisp"') == String("/tmp/x.lisp")
    assert one('#P"y"') == String("y")
    assert [n.value for n in one("(#x1F #b101 #o17)").items] == [31, 5, 15]
    assert show(one("(:use #:common-lisp #:cram-designators)")) == (
        "(:USE #:COMMON-LISP #:CRAM-DESIGNATORS)"
    )
    assert show(one("#'(lambda (x) x)")) == "(FUNCTION (LAMBDA (X) X))"


def test_floats_and_ratios_are_exact() -> None:
    items = one("(1.0d0 2.5e-3 -4/6 1.5f0 1e-300)").items
    assert [i.value for i in items] == [
        1,
        Fraction(1, 400),
        Fraction(-2, 3),
        Fraction(3, 2),
        Fraction(1, 10**300),
    ]


def test_backslash_escapes_in_symbols() -> None:
    assert one("a\\b") == Symbol("Ab")


def test_invalid_utf8_is_located_at_the_first_bad_byte(tmp_path) -> None:
    path = tmp_path / "latin1.lisp"
    path.write_bytes("(defun f ()\n  ;; caf\u00e9 \u00e9\n  1)\n".encode("latin-1"))
    with pytest.raises(CplError, match="invalid UTF-8") as info:
        read_file(path)
    assert info.value.span == Span(str(path), 2, 9)


@pytest.mark.parametrize("opener", ["(", "(progn ", "'"])
def test_deep_nesting_is_a_located_error_not_a_recursion_error(opener: str) -> None:
    text = opener * 100_000 + "x" + ")" * (100_000 if "(" in opener else 0)
    with pytest.raises(CplError, match="nested deeper than 1000") as info:
        read_text(text, "deep.lisp")
    assert info.value.span.line == 1
    ok = opener * 900 + "x" + ")" * (900 if "(" in opener else 0)
    assert len(read_text(ok, "ok.lisp")) == 1


def test_quoted_alist_of_dotted_pairs_runs() -> None:
    from seecer.cpl.expand import expand_program
    from seecer.cpl.interp import run

    text = """
    (defparameter *colors* '((:spoon . "Black") (:bowl . "Red")))
    (defun main () (list (cdr (assoc :bowl *colors*)) (car (first *colors*))
                         (cdr (cons 1 2)) (consp (cons 1 2))))
    """
    trace = run(expand_program(read_text(text, "t")), "main", [], world=None)
    assert trace.result == ("Red", Keyword("SPOON"), 2, True)
    with pytest.raises(CplError, match="a dotted list is not a form"):
        expand_program(read_text("(defun f () (a . b))", "t"))


def test_empty_feature_expressions() -> None:
    # `#+(or)` is never true, `#-(and)` never false: the usual way to comment a form out
    assert show(one("(a #+(or) b #-(and) c #+(and) d #-(or) e)")) == "(A D E)"
