"""Unit tests of the `.e` parser and loader: exact trees, spans, errors, load resolution."""

from __future__ import annotations

from pathlib import Path

import pytest

from seecer.dec import loader as loader_mod
from seecer.dec.errors import DecSyntaxError, LoadError
from seecer.dec.loader import LoadedProgram, load_program
from seecer.dec.parser import parse_file, parse_formula, parse_text
from seecer.dec.syntax import (
    App,
    Arith,
    Atom,
    Binary,
    Compare,
    CompletionDecl,
    ConstantDecl,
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
    Span,
    SymbolDecl,
    SymbolListDecl,
    Var,
)


def f(text: str):
    """Parse one formula."""
    return parse_formula(text)


def stmts(text: str) -> tuple:
    return parse_text(text, "t.e").statements


def A(name: str, *args) -> Atom:  # noqa: N802 - reads like the formula
    return Atom(name, tuple(args))


def V(name: str) -> Var:  # noqa: N802
    return Var(name)


def forall(vs: str, body) -> Quant:
    return Quant("forall", tuple(Var(v) for v in vs.split(",")), body)


def exists(vs: str, body) -> Quant:
    return Quant("exists", tuple(Var(v) for v in vs.split(",")), body)


def B(op: str, left, right) -> Binary:  # noqa: N802
    return Binary(op, left, right)


# ---------------------------------------------------------------- precedence and scope


def test_connective_precedence() -> None:
    assert f("A | B & C -> D <-> E") == B(
        "<->", B("->", B("|", A("A"), B("&", A("B"), A("C"))), A("D")), A("E")
    )


def test_implication_and_iff_share_a_level_left_associative() -> None:
    # As the DEC reasoner's yacc grammar: ('left', 'IMPLIES', 'EQUIV').
    assert f("A -> B -> C") == B("->", B("->", A("A"), A("B")), A("C"))
    assert f("A <-> B -> C") == B("->", B("<->", A("A"), A("B")), A("C"))
    assert f("A -> B <-> C") == B("<->", B("->", A("A"), A("B")), A("C"))
    assert f("A -> (B -> C)") == B("->", A("A"), B("->", A("B"), A("C")))


def test_unparenthesised_chain_is_marked() -> None:
    chain = f("A -> B <-> C")
    assert isinstance(chain, Binary) and chain.chain
    assert not f("(A -> B) <-> C").chain
    assert not f("A -> (B <-> C)").chain
    assert not f("A & B -> C").chain


def test_and_or_left_associative() -> None:
    assert f("A & B & C") == B("&", B("&", A("A"), A("B")), A("C"))
    assert f("A | B | C") == B("|", B("|", A("A"), A("B")), A("C"))


def test_not_binds_tightest() -> None:
    assert f("!A & B") == B("&", Not(A("A")), A("B"))
    assert f("!!A") == Not(Not(A("A")))


def test_quantifier_extends_right() -> None:
    assert f("[x] A -> B") == forall("x", B("->", A("A"), A("B")))
    assert f("A & [x] B -> C") == B("&", A("A"), forall("x", B("->", A("B"), A("C"))))
    assert f("[x,y] {z} A(x,y,z)") == forall("x,y", exists("z", A("A", V("x"), V("y"), V("z"))))


def test_quantifier_stops_at_parenthesis() -> None:
    body = B("&", A("Happens", V("e"), V("t")), A("Terminates", V("e"), V("f"), V("t")))
    assert f("!({e} Happens(e,t) & Terminates(e,f,t))") == Not(exists("e", body))
    assert f("({x} A(x)) & B") == B("&", exists("x", A("A", V("x"))), A("B"))


def test_not_of_quantifier_extends_right() -> None:
    assert f("!{e} A(e) & B") == Not(exists("e", B("&", A("A", V("e")), A("B"))))


def test_parenthesised_formula_and_term() -> None:
    assert f("(belief = BOn(agent,surface2))") == Compare(
        "=", V("belief"), App("BOn", (V("agent"), V("surface2")))
    )
    assert f("h = (height1 + offset)") == Compare(
        "=", V("h"), Arith("+", V("height1"), V("offset"))
    )


# ---------------------------------------------------------------- terms


def test_arithmetic() -> None:
    assert f("P(time+1)") == A("P", Arith("+", V("time"), Int(1)))
    assert f("height2=height1-offset") == Compare(
        "=", V("height2"), Arith("-", V("height1"), V("offset"))
    )
    assert f("x = -3") == Compare("=", V("x"), Int(-3))
    assert f("x = -y") == Compare("=", V("x"), Neg(V("y")))
    assert f("v = value2+value3*2") == Compare(
        "=", V("v"), Arith("+", V("value2"), Arith("*", V("value3"), Int(2)))
    )
    assert f("v = a-b-c") == Compare("=", V("v"), Arith("-", Arith("-", V("a"), V("b")), V("c")))
    assert f("v = a/b%c") == Compare("=", V("v"), Arith("%", Arith("/", V("a"), V("b")), V("c")))


def test_comparisons() -> None:
    for op in ("<", "<=", "=", ">=", ">", "!="):
        assert f(f"a {op} B") == Compare(op, V("a"), Name("B"))
    assert f("time1!=time2") == Compare("!=", V("time1"), V("time2"))
    assert f("a < b & c > 1") == B("&", Compare("<", V("a"), V("b")), Compare(">", V("c"), Int(1)))


def test_applications_and_names() -> None:
    assert f("Alive()") == A("Alive")
    assert f("Alive") == A("Alive")
    assert f("HoldsAt(Alive(), t)") == A("HoldsAt", App("Alive", ()), V("t"))
    assert f("HoldsAt(Alive, t)") == A("HoldsAt", Name("Alive"), V("t"))
    assert f("Side1(gate)=position") == Compare("=", App("Side1", (V("gate"),)), V("position"))
    assert f("P(F(G(X)), 12)") == A("P", App("F", (App("G", (Name("X"),)),)), Int(12))


# ---------------------------------------------------------------- statements


def test_declarations() -> None:
    text = """
sort object
sort agent: object
sort a, b: c
reified sort belief
fluent Awake(agent)
fluent Spilt()
event WakeUp(agent, time)
predicate Adjacent(location,location)
function Side1(gate): position
agent James, Jessie
belief BOn(object,surface), BSatiated(agent)
range time 0 10
range desirability -1 1
option encoding 3
option renaming off
load foundations/EC.e
completion Delta Happens
completion Happens
noninertial ItsBlack, ItsWhite
manualrelease A
mutex Idle, DialTone
xor Run, Drive
ignore Foo
"""
    assert stmts(text) == (
        SortDecl(("object",), None, False, Span("t.e", 2, 1)),
        SortDecl(("agent",), "object", False, Span("t.e", 3, 1)),
        SortDecl(("a", "b"), "c", False, Span("t.e", 4, 1)),
        SortDecl(("belief",), None, True, Span("t.e", 5, 1)),
        SymbolDecl("fluent", "Awake", ("agent",), None, Span("t.e", 6, 1), (Span("t.e", 6, 14),)),
        SymbolDecl("fluent", "Spilt", (), None, Span("t.e", 7, 1)),
        SymbolDecl(
            "event",
            "WakeUp",
            ("agent", "time"),
            None,
            Span("t.e", 8, 1),
            (Span("t.e", 8, 14), Span("t.e", 8, 21)),
        ),
        SymbolDecl(
            "predicate",
            "Adjacent",
            ("location", "location"),
            None,
            Span("t.e", 9, 1),
            (Span("t.e", 9, 20), Span("t.e", 9, 29)),
        ),
        SymbolDecl(
            "function", "Side1", ("gate",), "position", Span("t.e", 10, 1), (Span("t.e", 10, 16),)
        ),
        ConstantDecl(
            "agent",
            (("James", (), Span("t.e", 11, 7)), ("Jessie", (), Span("t.e", 11, 14))),
            Span("t.e", 11, 1),
        ),
        ConstantDecl(
            "belief",
            (
                ("BOn", ("object", "surface"), Span("t.e", 12, 8)),
                ("BSatiated", ("agent",), Span("t.e", 12, 29)),
            ),
            Span("t.e", 12, 1),
        ),
        RangeDecl("time", 0, 10, Span("t.e", 13, 1)),
        RangeDecl("desirability", -1, 1, Span("t.e", 14, 1)),
        OptionDecl("encoding", "3", Span("t.e", 15, 1)),
        OptionDecl("renaming", "off", Span("t.e", 16, 1)),
        LoadDecl("foundations/EC.e", Span("t.e", 17, 1)),
        CompletionDecl("Delta", "Happens", Span("t.e", 18, 1)),
        CompletionDecl(None, "Happens", Span("t.e", 19, 1)),
        SymbolListDecl("noninertial", ("ItsBlack", "ItsWhite"), Span("t.e", 20, 1)),
        SymbolListDecl("manualrelease", ("A",), Span("t.e", 21, 1)),
        SymbolListDecl("mutex", ("Idle", "DialTone"), Span("t.e", 22, 1)),
        SymbolListDecl("xor", ("Run", "Drive"), Span("t.e", 23, 1)),
        SymbolListDecl("ignore", ("Foo",), Span("t.e", 24, 1)),
    )


def test_zero_ary_symbol_without_parentheses() -> None:
    assert stmts("fluent Alive\n") == (SymbolDecl("fluent", "Alive", (), None, Span("t.e", 1, 1)),)


def test_multiline_sentence_label_and_comments() -> None:
    text = """; header comment. with a dot
[agent,time] ; a comment. here
HoldsAt(Awake(agent),time) ->
  !Happens(WakeUp(agent),time).   ; trailing.

Delta: Happens(WakeUp(James),0).
"""
    first, second = stmts(text)
    assert first == FormulaStmt(
        forall(
            "agent,time",
            B(
                "->",
                A("HoldsAt", App("Awake", (V("agent"),)), V("time")),
                Not(A("Happens", App("WakeUp", (V("agent"),)), V("time"))),
            ),
        ),
        None,
        Span("t.e", 2, 1),
    )
    assert second == FormulaStmt(
        A("Happens", App("WakeUp", (Name("James"),)), Int(0)), "Delta", Span("t.e", 6, 1)
    )


def test_sentences_starting_with_a_variable() -> None:
    assert stmts("value1=value2.\n")[0].formula == Compare("=", V("value1"), V("value2"))
    (stmt,) = stmts("height2=height1-offset ->\n  P(height2).\n")
    assert stmt.formula == B(
        "->",
        Compare("=", V("height2"), Arith("-", V("height1"), V("offset"))),
        A("P", V("height2")),
    )


def test_two_sentences_on_one_line() -> None:
    assert [s.formula for s in stmts("A. B(1).\n")] == [A("A"), A("B", Int(1))]


def test_safety_and_goal_statements() -> None:
    text = "safety NoCrash: [t] !HoldsAt(Crashed(), t).\ngoal Home:\n  HoldsAt(At(Home), 5).\n"
    safety, goal = stmts(text)
    assert safety == FormulaStmt(
        forall("t", Not(A("HoldsAt", App("Crashed", ()), V("t")))),
        None,
        Span("t.e", 1, 1),
        kind="safety",
        name="NoCrash",
    )
    assert goal == FormulaStmt(
        A("HoldsAt", App("At", (Name("Home"),)), Int(5)),
        None,
        Span("t.e", 2, 1),
        kind="goal",
        name="Home",
    )


# ---------------------------------------------------------------- spans


def test_spans_of_nodes() -> None:
    (stmt,) = stmts("\n\n  Delta: [x]\n   P(x,\n     F(Y)) & x != 3.\n")
    assert stmt.span == Span("t.e", 3, 3)
    quant = stmt.formula
    assert quant.span == Span("t.e", 3, 10)
    assert quant.variables[0].span == Span("t.e", 3, 11)
    conj = quant.body
    assert conj.span == Span("t.e", 4, 4)
    atom, cmp = conj.left, conj.right
    assert atom.span == Span("t.e", 4, 4)
    assert atom.args[0].span == Span("t.e", 4, 6)
    assert atom.args[1].span == Span("t.e", 5, 6)
    assert atom.args[1].args[0].span == Span("t.e", 5, 8)
    assert cmp.span == Span("t.e", 5, 14)
    assert cmp.right.span == Span("t.e", 5, 19)


# ---------------------------------------------------------------- errors


@pytest.mark.parametrize(
    ("text", "line", "col", "message"),
    [
        ("sort a\nrange time 0\n", 2, 13, "expected an integer"),
        ("range time a b\n", 1, 12, "unexpected 'a'"),
        ("sort\n", 1, 5, "expected a sort name"),
        ("function F(x)\n", 1, 14, "expected ':'"),
        ("fluent F(x\n", 1, 11, "expected ')'"),
        ("fluent f(x)\n", 1, 8, "unexpected 'f'"),
        ("agent Foo Bar\n", 1, 11, "unexpected 'Bar'"),
        ("completion\n", 1, 11, "expected a label or predicate name"),
        ("option foo\n", 1, 11, "has no value"),
        ("load\n", 1, 5, "file name"),
        ("reified foo\n", 1, 9, "expected 'sort'"),
        ("\n[x] A(x) &\n  B(x)\nfluent G()\n", 3, 7, "sentence does not end with '.'"),
        ("\n\n  [x] A(x)\n", 3, 3, "unexpected end of file inside a sentence"),
        ("P(E, ).\n", 1, 6, "unexpected ')', expected a formula"),
        ("P(E,\n  .\n", 2, 3, "unexpected '.'"),
        ("a < b < c.\n", 1, 7, "unexpected '<'"),
        ("x\n  + time.\n", 1, 1, "expected a formula"),
        ("  A & time.\n", 1, 7, "expected a formula"),
        ("!(x+1).\n", 1, 3, "expected a formula"),
        ("(a<b)<c.\n", 1, 2, "expected a term"),
        ("P((A & B)).\n", 1, 4, "expected a term"),
        ("A # B.\n", 1, 3, "unexpected character '#'"),
        ("[X] A.\n", 1, 2, "expected a variable"),
        ("A(x)).\n", 1, 5, "unexpected ')'"),
    ],
)
def test_syntax_errors(text: str, line: int, col: int, message: str) -> None:
    with pytest.raises(DecSyntaxError) as info:
        parse_text(text, "t.e")
    assert info.value.span == Span("t.e", line, col)
    assert message in info.value.message


def test_parse_file_missing_is_syntax_error(tmp_path: Path) -> None:
    with pytest.raises(DecSyntaxError):
        parse_file(tmp_path / "nope.e")


# ---------------------------------------------------------------- loader


def write(path: Path, text: str) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text, encoding="utf-8")
    return path


def sorts(program: LoadedProgram) -> list[str]:
    return [s.names[0] for s in program.statements if isinstance(s, SortDecl)]


def test_load_relative_and_order(tmp_path: Path) -> None:
    main = write(tmp_path / "main.e", "sort a\nload sub/b.e\nsort z\n")
    write(tmp_path / "sub" / "b.e", "sort b\nload c.e\n")
    write(tmp_path / "sub" / "c.e", "sort c\n")
    program = load_program(str(main))
    assert sorts(program) == ["a", "b", "c", "z"]
    assert program.files == [str(main), str(tmp_path / "sub/b.e"), str(tmp_path / "sub/c.e")]
    assert not any(isinstance(s, LoadDecl) for s in program.statements)


def test_load_twice_is_once(tmp_path: Path) -> None:
    main = write(tmp_path / "main.e", "load b.e\nload c.e\nload ./b.e\n")
    write(tmp_path / "b.e", "sort b\n")
    write(tmp_path / "c.e", "load b.e\nsort c\n")
    program = load_program(str(main))
    assert sorts(program) == ["b", "c"]
    assert len(program.files) == 3


def test_load_include_dir_and_cwd(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    main = write(tmp_path / "m" / "main.e", "load lib.e\nload here.e\n")
    write(tmp_path / "inc" / "lib.e", "sort lib\n")
    write(tmp_path / "cwd" / "here.e", "sort here\n")
    monkeypatch.chdir(tmp_path / "cwd")
    program = load_program(str(main), [str(tmp_path / "inc")])
    assert sorts(program) == ["lib", "here"]


def test_load_prefers_including_directory(tmp_path: Path) -> None:
    main = write(tmp_path / "m" / "main.e", "load lib.e\n")
    write(tmp_path / "m" / "lib.e", "sort local\n")
    write(tmp_path / "inc" / "lib.e", "sort included\n")
    assert sorts(load_program(str(main), [str(tmp_path / "inc")])) == ["local"]


def test_load_builtin_foundations(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    builtin = tmp_path / "builtin"
    write(builtin / "EC.e", "sort time\n")
    monkeypatch.setattr(loader_mod, "FOUNDATIONS_DIR", builtin)
    monkeypatch.chdir(tmp_path)
    main = write(tmp_path / "m" / "main.e", "load foundations/EC.e\n")
    program = load_program(str(main))
    assert sorts(program) == ["time"]
    assert program.files[-1] == str(builtin / "EC.e")


def test_load_missing_file(tmp_path: Path) -> None:
    main = write(tmp_path / "main.e", "sort a\n  load nothere.e\n")
    with pytest.raises(LoadError) as info:
        load_program(str(main), [str(tmp_path / "inc")])
    assert info.value.span == Span(str(main), 2, 3)
    assert "cannot load 'nothere.e': not found in" in info.value.message
    assert str(tmp_path / "inc" / "nothere.e") in info.value.message


def test_load_cycle(tmp_path: Path) -> None:
    main = write(tmp_path / "a.e", "load b.e\n")
    b = write(tmp_path / "b.e", "sort b\nload a.e\n")
    with pytest.raises(LoadError) as info:
        load_program(str(main))
    assert info.value.span == Span(str(b), 2, 1)
    assert "cycle" in info.value.message


def test_load_self(tmp_path: Path) -> None:
    main = write(tmp_path / "a.e", "load a.e\n")
    with pytest.raises(LoadError) as info:
        load_program(str(main))
    assert info.value.span == Span(str(main), 1, 1)
