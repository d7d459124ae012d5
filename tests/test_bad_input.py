"""Malformed `.e` input: every kind gives `file:line:col: message` on stderr and exit 2.

Each test writes a small file into tmp_path, runs `seecer.cli.main(["dec", FILE])`
in-process and checks the exit code, the exact line and column, and a phrase of
the message; never a Python traceback.  One test runs the real command in a
subprocess to prove that no traceback reaches the user.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from seecer.cli import EXIT_BAD_INPUT, EXIT_OK, main

# A small valid domain; the test text goes after it, from line BODY on.
PRELUDE = """\
load foundations/Root.e
load foundations/EC.e
sort agent
sort room
fluent Awake(agent)
fluent In(agent,room)
event WakeUp(agent)
predicate Tall(agent)
function Height(agent): integer
agent James
room Kitchen
range time 0 1
range offset 1 1
"""
BODY = PRELUDE.count("\n") + 1  # the first line after the prelude


def write(tmp_path: Path, text: str, name: str = "t.e") -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def run_main(capsys, path: Path, *extra: str) -> tuple[int, str, str]:
    rc = main(["dec", str(path), "--models", "1", *extra])
    out, err = capsys.readouterr()
    return rc, out, err


def bad(tmp_path: Path, capsys, body: str, *, prelude: str = PRELUDE) -> tuple[Path, str]:
    """Run a file made of prelude + body; assert exit 2 and no traceback; return stderr."""
    path = write(tmp_path, prelude + body)
    rc, _out, err = run_main(capsys, path)
    assert rc == EXIT_BAD_INPUT, err
    assert "Traceback" not in err
    assert "internal error" not in err
    return path, err.strip()


def assert_located(err: str, path: Path | str, line: int, col: int, phrase: str) -> None:
    """stderr is exactly one `path:line:col: message` line whose message contains phrase."""
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    prefix = f"{path}:{line}:{col}: "
    assert lines[0].startswith(prefix), f"expected {prefix!r}, got {lines[0]!r}"
    assert phrase in lines[0][len(prefix) :], lines[0]


def col_of(text: str, needle: str, nth: int = 1) -> int:
    """1-based column of the nth occurrence of needle in a one-line text."""
    pos = -1
    for _ in range(nth):
        pos = text.index(needle, pos + 1)
    return pos + 1


# ---------------------------------------------------------------- syntax errors in formulas


def test_unbalanced_parenthesis_points_at_the_period(tmp_path, capsys):
    line = "HoldsAt(Awake(James),0."
    path, err = bad(tmp_path, capsys, line + "\n")
    assert_located(err, path, BODY, col_of(line, "."), "unexpected '.', expected ')' or ','")


def test_extra_closing_parenthesis(tmp_path, capsys):
    line = "HoldsAt(Awake(James),0))."
    path, err = bad(tmp_path, capsys, line + "\n")
    assert_located(err, path, BODY, col_of(line, ")", 3), "unexpected ')'")


def test_unclosed_parenthesis_in_quantified_sentence(tmp_path, capsys):
    line = "[agent] Tall(agent) -> (HoldsAt(Awake(agent),0)."
    path, err = bad(tmp_path, capsys, line + "\n")
    assert_located(err, path, BODY, col_of(line, "."), "expected ')'")


def test_missing_period_at_end_of_file(tmp_path, capsys):
    path, err = bad(tmp_path, capsys, "HoldsAt(Awake(James),0)\n")
    assert_located(err, path, BODY, 1, "missing '.'")


def test_missing_period_before_next_statement(tmp_path, capsys):
    line = "Tall(James)"
    path, err = bad(tmp_path, capsys, line + "\nagent Bob\n")
    # Just after the last character of the unfinished sentence.
    assert_located(err, path, BODY, len(line) + 1, "sentence does not end with '.'")


def test_implication_with_nothing_after(tmp_path, capsys):
    line = "HoldsAt(Awake(James),0) ->."
    path, err = bad(tmp_path, capsys, line + "\n")
    assert_located(err, path, BODY, col_of(line, "."), "expected a formula")


def test_conjunction_with_nothing_after(tmp_path, capsys):
    line = "Tall(James) & ."
    path, err = bad(tmp_path, capsys, line + "\n")
    assert_located(err, path, BODY, col_of(line, "."), "expected a formula")


def test_operator_with_missing_operand_inside_term(tmp_path, capsys):
    line = "HoldsAt(Awake(James), 1+)."
    path, err = bad(tmp_path, capsys, line + "\n")
    assert_located(err, path, BODY, col_of(line, ")", 2), "unexpected ')', expected a term")


def test_stray_name_after_formula(tmp_path, capsys):
    line = "Tall(James) -> Tall(James) James."
    path, err = bad(tmp_path, capsys, line + "\n")
    assert_located(err, path, BODY, col_of(line, "James", 3), "unexpected 'James'")


def test_bad_character(tmp_path, capsys):
    line = "Tall(James) $ Tall(James)."
    path, err = bad(tmp_path, capsys, line + "\n")
    assert_located(err, path, BODY, col_of(line, "$"), "unexpected character '$'")


def test_error_on_second_line_of_a_multiline_sentence(tmp_path, capsys):
    body = "[agent]\n  Tall(agent) ->\n    HoldsAt(Awake(agent) 0).\n"
    path, err = bad(tmp_path, capsys, body)
    assert_located(err, path, BODY + 2, col_of("    HoldsAt(Awake(agent) 0).", "0"), "'0'")


# ---------------------------------------------------------------- bad declaration lines


def test_range_with_one_bound(tmp_path, capsys):
    line = "range time 0"
    path, err = bad(tmp_path, capsys, line + "\n")
    assert_located(err, path, BODY, len(line) + 1, "unexpected end of line, expected an integer")


def test_range_with_names_for_bounds(tmp_path, capsys):
    path, err = bad(tmp_path, capsys, "range time a b\n")
    assert_located(err, path, BODY, 12, "unexpected 'a', expected an integer")


def test_empty_range(tmp_path, capsys):
    path, err = bad(tmp_path, capsys, "range time 3 1\n")
    assert_located(err, path, BODY, 1, "empty range for sort 'time': 3 > 1")


def test_function_without_result_sort(tmp_path, capsys):
    line = "function F(agent)"
    path, err = bad(tmp_path, capsys, line + "\n")
    assert_located(err, path, BODY, len(line) + 1, "unexpected end of line, expected ':'")


def test_function_result_sort_without_colon(tmp_path, capsys):
    line = "function F(agent) integer"
    path, err = bad(tmp_path, capsys, line + "\n")
    assert_located(err, path, BODY, col_of(line, "integer"), "unexpected 'integer', expected ':'")


def test_unclosed_argument_list_in_declaration(tmp_path, capsys):
    line = "predicate Q(agent, room"
    path, err = bad(tmp_path, capsys, line + "\n")
    assert_located(err, path, BODY, len(line) + 1, "expected ')'")


def test_lowercase_symbol_name(tmp_path, capsys):
    path, err = bad(tmp_path, capsys, "fluent lower\n")
    assert_located(err, path, BODY, 8, "expected a fluent name (uppercase)")


def test_constant_of_plain_sort_with_arguments(tmp_path, capsys):
    path, err = bad(tmp_path, capsys, "agent Bob(room)\n")
    assert_located(err, path, BODY, 7, "cannot take arguments")


# ---------------------------------------------------------------- undeclared sorts


def test_undeclared_parent_sort_is_reported(tmp_path, capsys):
    path, err = bad(tmp_path, capsys, "sort a: nosuch\n")
    assert f"{path}:{BODY}:" in err
    assert "undeclared sort 'nosuch'" in err


def test_undeclared_parent_sort_points_at_the_name(tmp_path, capsys):
    line = "sort a: nosuch"
    path, err = bad(tmp_path, capsys, line + "\n")
    assert_located(err, path, BODY, col_of(line, "nosuch"), "undeclared sort 'nosuch'")


def test_undeclared_sort_in_fluent_declaration(tmp_path, capsys):
    line = "fluent Foo(nosuch)"
    path, err = bad(tmp_path, capsys, line + "\n")
    assert_located(err, path, BODY, col_of(line, "nosuch"), "undeclared sort 'nosuch'")


def test_undeclared_sort_in_second_argument(tmp_path, capsys):
    line = "event Go(agent, nosuch)"
    path, err = bad(tmp_path, capsys, line + "\n")
    assert_located(err, path, BODY, col_of(line, "nosuch"), "undeclared sort 'nosuch'")


def test_undeclared_function_result_sort_points_at_the_name(tmp_path, capsys):
    line = "function G(agent): nosuch"
    path, err = bad(tmp_path, capsys, line + "\n")
    assert_located(err, path, BODY, col_of(line, "nosuch"), "undeclared sort 'nosuch'")


def test_constant_of_undeclared_sort(tmp_path, capsys):
    path, err = bad(tmp_path, capsys, "nosuch Bob\n")
    assert_located(err, path, BODY, 1, "undeclared sort 'nosuch'")


def test_variable_of_undeclared_sort(tmp_path, capsys):
    path, err = bad(tmp_path, capsys, "[nosuch] Tall(James).\n")
    assert_located(err, path, BODY, 2, "variable 'nosuch' has undeclared sort 'nosuch'")


def test_second_variable_of_undeclared_sort(tmp_path, capsys):
    line = "[agent, thing2] Tall(agent)."
    path, err = bad(tmp_path, capsys, line + "\n")
    assert_located(err, path, BODY, col_of(line, "thing2"), "undeclared sort 'thing'")


def test_range_of_undeclared_sort(tmp_path, capsys):
    line = "range nosuch 0 3"
    path, err = bad(tmp_path, capsys, line + "\n")
    assert_located(err, path, BODY, 1, "'nosuch'")
    assert "undeclared" in err


def test_range_of_non_integer_sort(tmp_path, capsys):
    path, err = bad(tmp_path, capsys, "range agent 0 3\n")
    assert_located(err, path, BODY, 1, "'agent'")
    assert "integer" in err


# ---------------------------------------------------------------- undeclared symbols


def test_undeclared_predicate(tmp_path, capsys):
    path, err = bad(tmp_path, capsys, "Nope(James).\n")
    assert_located(err, path, BODY, 1, "undeclared predicate 'Nope'")


def test_undeclared_predicate_inside_formula(tmp_path, capsys):
    line = "Tall(James) -> !Nope(James)."
    path, err = bad(tmp_path, capsys, line + "\n")
    assert_located(err, path, BODY, col_of(line, "Nope"), "undeclared predicate 'Nope'")


def test_undeclared_constant(tmp_path, capsys):
    line = "Tall(Bob)."
    path, err = bad(tmp_path, capsys, line + "\n")
    assert_located(err, path, BODY, col_of(line, "Bob"), "undeclared constant 'Bob'")


def test_undeclared_function(tmp_path, capsys):
    line = "Weight(James) = 3."
    path, err = bad(tmp_path, capsys, line + "\n")
    assert_located(err, path, BODY, 1, "undeclared function or fluent 'Weight'")


def test_undeclared_fluent_in_holdsat(tmp_path, capsys):
    line = "HoldsAt(Asleep(James), 0)."
    path, err = bad(tmp_path, capsys, line + "\n")
    assert_located(err, path, BODY, col_of(line, "Asleep"), "undeclared function or fluent")


def test_constant_applied_to_arguments(tmp_path, capsys):
    line = "Tall(James(James))."
    path, err = bad(tmp_path, capsys, line + "\n")
    assert_located(err, path, BODY, 6, "constant 'James' cannot take arguments")


def test_constant_used_as_predicate(tmp_path, capsys):
    path, err = bad(tmp_path, capsys, "James.\n")
    assert_located(err, path, BODY, 1, "'James' is a constant of sort 'agent', not a predicate")


def test_predicate_used_as_term(tmp_path, capsys):
    line = "HoldsAt(Tall, 0)."
    path, err = bad(tmp_path, capsys, line + "\n")
    assert_located(err, path, BODY, col_of(line, "Tall"), "predicate 'Tall' used as a term")


def test_fluent_used_as_predicate_suggests_holdsat(tmp_path, capsys):
    path, err = bad(tmp_path, capsys, "Awake(James).\n")
    assert_located(err, path, BODY, 1, "'Awake' is a fluent, not a predicate")
    assert "HoldsAt(Awake(...), time)" in err


def test_event_used_as_predicate_suggests_happens(tmp_path, capsys):
    line = "[agent] Tall(agent) -> WakeUp(agent)."
    path, err = bad(tmp_path, capsys, line + "\n")
    assert_located(err, path, BODY, col_of(line, "WakeUp"), "'WakeUp' is a event")
    assert "Happens(WakeUp(...), time)" in err


# ---------------------------------------------------------------- arity


def test_predicate_arity(tmp_path, capsys):
    path, err = bad(tmp_path, capsys, "Tall(James,James).\n")
    assert_located(err, path, BODY, 1, "'Tall' takes 1 argument, given 2")


def test_predicate_arity_too_few(tmp_path, capsys):
    line = "HoldsAt(Awake(James))."
    path, err = bad(tmp_path, capsys, line + "\n")
    assert_located(err, path, BODY, 1, "'HoldsAt' takes 2 arguments, given 1")


def test_fluent_arity(tmp_path, capsys):
    line = "HoldsAt(Awake(James,James),0)."
    path, err = bad(tmp_path, capsys, line + "\n")
    assert_located(err, path, BODY, col_of(line, "Awake"), "'Awake' takes 1 argument, given 2")


def test_fluent_arity_bare_name(tmp_path, capsys):
    line = "HoldsAt(In, 0)."
    path, err = bad(tmp_path, capsys, line + "\n")
    assert_located(err, path, BODY, col_of(line, "In"), "'In' takes 2 arguments, given 0")


def test_function_arity(tmp_path, capsys):
    path, err = bad(tmp_path, capsys, "Height(James,James)=1.\n")
    assert_located(err, path, BODY, 1, "'Height' takes 1 argument, given 2")


# ---------------------------------------------------------------- sorts of arguments


def test_constant_where_fluent_expected(tmp_path, capsys):
    line = "HoldsAt(James, 0)."
    path, err = bad(tmp_path, capsys, line + "\n")
    assert_located(
        err,
        path,
        BODY,
        col_of(line, "James"),
        "argument 1 of 'HoldsAt' must be of sort 'fluent', got a term of sort 'agent'",
    )


def test_room_where_agent_expected(tmp_path, capsys):
    line = "HoldsAt(In(Kitchen,Kitchen),0)."
    path, err = bad(tmp_path, capsys, line + "\n")
    assert_located(
        err,
        path,
        BODY,
        col_of(line, "Kitchen"),
        "argument 1 of 'In' must be of sort 'agent', got a term of sort 'room'",
    )


def test_event_where_fluent_expected(tmp_path, capsys):
    line = "[time] HoldsAt(WakeUp(James), time)."
    path, err = bad(tmp_path, capsys, line + "\n")
    assert_located(err, path, BODY, col_of(line, "WakeUp"), "must be of sort 'fluent'")


def test_integer_where_agent_expected(tmp_path, capsys):
    path, err = bad(tmp_path, capsys, "Tall(3).\n")
    assert_located(err, path, BODY, 6, "got a term of sort 'integer'")


def test_agent_where_time_expected(tmp_path, capsys):
    line = "HoldsAt(Awake(James), James)."
    path, err = bad(tmp_path, capsys, line + "\n")
    assert_located(err, path, BODY, col_of(line, "James", 2), "argument 2 of 'HoldsAt'")


def test_equality_between_unrelated_sorts(tmp_path, capsys):
    path, err = bad(tmp_path, capsys, "James = Kitchen.\n")
    assert_located(err, path, BODY, 1, "cannot compare a term of sort 'agent' with one of sort")


# ---------------------------------------------------------------- free variables


def test_free_variable(tmp_path, capsys):
    line = "HoldsAt(Awake(agent),0)."
    path, err = bad(tmp_path, capsys, line + "\n")
    assert_located(err, path, BODY, col_of(line, "agent"), "free variable 'agent'")
    assert "[agent]" in err


def test_free_variable_outside_its_quantifier(tmp_path, capsys):
    line = "({agent} Tall(agent)) -> HoldsAt(Awake(agent),0)."
    path, err = bad(tmp_path, capsys, line + "\n")
    assert_located(err, path, BODY, col_of(line, "agent", 3), "free variable 'agent'")


# ---------------------------------------------------------------- missing ranges


def test_missing_range_of_quantified_integer_sort(tmp_path, capsys):
    body = "sort level: integer\n[level] level > 0 -> Tall(James).\n"
    path, err = bad(tmp_path, capsys, body)
    # Either the quantified variable or the sort declaration is a fine place.
    places = (f"{path}:{BODY + 1}:2: ", f"{path}:{BODY}:1: ")
    assert err.startswith(places), err
    assert "missing range for integer sort 'level'" in err


def test_missing_range_of_integer_sort_is_bad_input(tmp_path, capsys):
    body = "sort level: integer\n[level] level > 0 -> Tall(James).\n"
    _path, err = bad(tmp_path, capsys, body)
    assert "missing range for integer sort 'level'" in err


def test_missing_time_range_is_bad_input(tmp_path, capsys):
    prelude = PRELUDE.replace("range time 0 1\n", "")
    _path, err = bad(tmp_path, capsys, "HoldsAt(Awake(James),0).\n", prelude=prelude)
    assert "missing range for sort 'time'" in err
    assert "range time 0 N" in err


def test_missing_time_range_is_located(tmp_path, capsys):
    prelude = PRELUDE.replace("range time 0 1\n", "")
    path, err = bad(tmp_path, capsys, "HoldsAt(Awake(James),0).\n", prelude=prelude)
    # Some file position (the main file, or where sort `time` is declared) must lead.
    assert re.match(r"^\S+\.e:[1-9][0-9]*:[1-9][0-9]*: ", err), err
    assert "missing range for sort 'time'" in err


# ---------------------------------------------------------------- loads


def test_load_of_missing_file(tmp_path, capsys):
    path, err = bad(tmp_path, capsys, "load nosuch.e\n")
    assert_located(err, path, BODY, 1, "cannot load 'nosuch.e': not found in")


def test_load_of_unreadable_file(tmp_path, capsys):
    (tmp_path / "binary.e").write_bytes(b"sort \xff\xfe\n")
    path, err = bad(tmp_path, capsys, "load binary.e\n")
    assert_located(err, path, BODY, 1, "cannot load")
    assert "binary.e" in err


def test_load_cycle(tmp_path, capsys):
    a = write(tmp_path, "load foundations/Root.e\nload b.e\n", "a.e")
    write(tmp_path, "sort thing\n\nload a.e\n", "b.e")
    rc, _out, err = run_main(capsys, a)
    assert rc == EXIT_BAD_INPUT
    # Located at the `load a.e` that closes the cycle (line 3 of b.e).
    assert_located(err, tmp_path / "b.e", 3, 1, "load cycle:")
    assert "a.e -> " in err and "b.e -> " in err


def test_self_load_is_a_cycle(tmp_path, capsys):
    a = write(tmp_path, "sort thing\nload a.e\n", "a.e")
    rc, _out, err = run_main(capsys, a)
    assert rc == EXIT_BAD_INPUT
    assert_located(err, a, 2, 1, "load cycle:")


def test_error_in_loaded_file_names_that_file(tmp_path, capsys):
    write(tmp_path, "sort thing\nthing A\nTall(A.\n", "inc.e")
    path, err = bad(tmp_path, capsys, "load inc.e\n")
    assert_located(err, tmp_path / "inc.e", 3, 7, "unexpected '.'")


def test_missing_main_file(tmp_path, capsys):
    missing = tmp_path / "absent.e"
    rc, _out, err = run_main(capsys, missing)
    assert rc == EXIT_BAD_INPUT
    assert "Traceback" not in err
    assert err.strip().startswith("seecer: error: cannot load")
    assert "absent.e" in err


# ---------------------------------------------------------------- misc checks


def test_end_outside_a_goal(tmp_path, capsys):
    line = "HoldsAt(Awake(James),End)."
    path, err = bad(tmp_path, capsys, line + "\n")
    assert_located(err, path, BODY, col_of(line, "End"), "'End' (the last timepoint)")
    assert "goal" in err


def test_less_than_between_non_integers(tmp_path, capsys):
    path, err = bad(tmp_path, capsys, "James < Kitchen.\n")
    assert_located(err, path, BODY, 1, "'<' needs integer terms, got sort 'agent'")


def test_less_than_right_operand_non_integer(tmp_path, capsys):
    line = "[time] time < James -> Tall(James)."
    path, err = bad(tmp_path, capsys, line + "\n")
    assert_located(err, path, BODY, col_of(line, "James"), "'<' needs integer terms")


def test_arithmetic_on_non_integer(tmp_path, capsys):
    line = "[agent] Height(agent) + James = 1."
    path, err = bad(tmp_path, capsys, line + "\n")
    assert_located(
        err, path, BODY, col_of(line, "James"), "'+' needs integer terms, got sort 'agent'"
    )


def test_time_plus_constant_in_happens(tmp_path, capsys):
    line = "[time] Happens(WakeUp(James), time+James)."
    path, err = bad(tmp_path, capsys, line + "\n")
    assert_located(err, path, BODY, col_of(line, "James", 2), "'+' needs integer terms")


def test_unary_minus_on_non_integer(tmp_path, capsys):
    path, err = bad(tmp_path, capsys, "-James = 1.\n")
    assert_located(err, path, BODY, 1, "'-' needs an integer term")


def test_function_without_value_is_located_at_grounding(tmp_path, capsys):
    line = "Height(James) = 3 -> Tall(James)."
    path, err = bad(tmp_path, capsys, line + "\n")
    assert_located(err, path, BODY, 1, "function Height has no value for (James)")
    assert "Height(James)=..." in err


def test_function_without_value_for_one_argument(tmp_path, capsys):
    line = "[agent] Height(agent) = 3 -> Tall(agent)."
    body = f"agent Jessie\nHeight(James)=3.\n{line}\n"
    path, err = bad(tmp_path, capsys, body)
    assert_located(
        err, path, BODY + 2, col_of(line, "Height"), "function Height has no value for (Jessie)"
    )


def test_function_given_two_values(tmp_path, capsys):
    path, err = bad(tmp_path, capsys, "Height(James)=3.\nHeight(James)=4.\n")
    assert_located(err, path, BODY + 1, 1, "function Height")
    assert "two values: 3 and 4" in err


def test_function_given_two_values_shows_the_term(tmp_path, capsys):
    path, err = bad(tmp_path, capsys, "Height(James)=3.\nHeight(James)=4.\n")
    assert_located(err, path, BODY + 1, 1, "Height(James)")


def test_completion_of_undeclared_predicate(tmp_path, capsys):
    path, err = bad(tmp_path, capsys, "completion Nope\n")
    assert_located(err, path, BODY, 1, "completion of undeclared predicate 'Nope'")


def test_completion_of_a_fluent(tmp_path, capsys):
    path, err = bad(tmp_path, capsys, "completion Delta Awake\n")
    assert_located(err, path, BODY, 1, "'Awake'")


def test_symbol_redeclared_differently(tmp_path, capsys):
    path, err = bad(tmp_path, capsys, "fluent Awake(room)\n")
    assert_located(err, path, BODY, 1, "'Awake' redeclared differently (first declared at")
    assert f"{path}:5:1" in err


def test_constant_redeclared_with_another_sort(tmp_path, capsys):
    path, err = bad(tmp_path, capsys, "room James\n")
    assert_located(err, path, BODY, 6, "constant 'James' already declared with sort 'agent'")


def test_constant_named_like_a_symbol(tmp_path, capsys):
    path, err = bad(tmp_path, capsys, "agent Awake\n")
    assert_located(err, path, BODY, 7, "'Awake' is already declared as a symbol")


def test_mutex_of_a_function(tmp_path, capsys):
    # Fluents, events and predicates may be mutex (as in the DEC reasoner); a function not.
    path, err = bad(tmp_path, capsys, "mutex Tall, Height\n")
    assert_located(err, path, BODY, 1, "'Height' is not a fluent, event or predicate")


def test_negative_models_option(tmp_path, capsys):
    path = write(tmp_path, PRELUDE)
    rc = main(["dec", str(path), "--models", "-1"])
    err = capsys.readouterr().err
    assert rc == EXIT_BAD_INPUT
    assert err.startswith("seecer: error: --models")


# ---------------------------------------------------------------- options


def test_unknown_option_is_not_an_error(tmp_path, capsys):
    path = write(tmp_path, PRELUDE + "option frobnicate on\n")
    rc, out, err = run_main(capsys, path)
    assert rc == EXIT_OK, err
    assert "1 model" in out


def test_unknown_option_warns_on_stderr(tmp_path, capsys):
    path = write(tmp_path, PRELUDE + "option frobnicate on\n")
    rc, _out, err = run_main(capsys, path)
    assert rc == EXIT_OK
    assert f"{path}:{BODY}:1: warning: unknown option 'frobnicate'" in err


# ---------------------------------------------------------------- positions after labels etc.


@pytest.mark.parametrize(
    ("body", "line", "col"),
    [
        ("Delta: Tall(Bob).\n", 0, 13),
        ("Tall(James). Tall(Bob).\n", 0, 19),
        ("Delta: [agent] Tall(agent) ->\n   Tall(Bob).\n", 1, 4 + len("Tall(")),
        ("safety S: Tall(Bob).\n", 0, 16),
        ("Tall(James). ; Tall(Bob\nTall(Bob).\n", 1, 6),
        ("Tall(James) ; comment\n  & Tall(Bob).\n", 1, 10),
    ],
)
def test_positions_after_labels_comments_and_line_breaks(tmp_path, capsys, body, line, col):
    path, err = bad(tmp_path, capsys, body)
    assert_located(err, path, BODY + line, col, "undeclared constant 'Bob'")


# ---------------------------------------------------------------- large valid input


def test_long_conjunction_is_not_an_internal_error(tmp_path, capsys):
    path = write(tmp_path, PRELUDE + " & ".join(["Tall(James)"] * 1000) + ".\n")
    rc, out, err = run_main(capsys, path)
    assert rc == EXIT_OK, err
    assert "1 model" in out


def test_moderate_conjunction_works(tmp_path, capsys):
    path = write(tmp_path, PRELUDE + " & ".join(["Tall(James)"] * 200) + ".\n")
    rc, out, err = run_main(capsys, path)
    assert rc == EXIT_OK, err
    assert "1 model" in out


# ---------------------------------------------------------------- a real process


@pytest.mark.parametrize(
    ("body", "line", "col", "phrase"),
    [
        ("HoldsAt(Awake(James),0.\n", BODY, 23, "expected ')' or ','"),
        ("Awake(James).\n", BODY, 1, "HoldsAt"),
        ("Height(James) = 3 -> Tall(James).\n", BODY, 1, "no value"),
    ],
)
def test_subprocess_reports_without_traceback(tmp_path, body, line, col, phrase):
    path = write(tmp_path, PRELUDE + body)
    env = dict(os.environ)
    env.pop("SEECER_DEBUG", None)
    proc = subprocess.run(
        [sys.executable, "-m", "seecer.cli", "dec", str(path)],
        capture_output=True,
        text=True,
        env=env,
        timeout=120,
    )
    assert proc.returncode == EXIT_BAD_INPUT
    assert "Traceback" not in proc.stderr
    assert proc.stdout == ""
    assert_located(proc.stderr, path, line, col, phrase)


@pytest.mark.skipif(shutil.which("seecer") is None, reason="console script not installed")
def test_console_script_reports_without_traceback(tmp_path):
    path = write(tmp_path, PRELUDE + "Tall(Bob).\n")
    env = dict(os.environ)
    env.pop("SEECER_DEBUG", None)
    proc = subprocess.run(
        ["seecer", "dec", str(path)], capture_output=True, text=True, env=env, timeout=120
    )
    assert proc.returncode == EXIT_BAD_INPUT
    assert "Traceback" not in proc.stderr
    assert_located(proc.stderr, path, BODY, 6, "undeclared constant 'Bob'")
