"""The symbolic interpreter against the concrete one, on every assignment of its inputs.

Each plan's inputs are symbolic choices whose options carry atoms ("input a has
value v"). For every assignment (one value per input) the symbolic interpreter
runs with an oracle that decides each branch and choice by that assignment, and
its result, read under the assignment, must be what the concrete interpreter
returns on the assigned values; where the concrete run raises an error, the
symbolic result must be a failure there (`Failed`), never a value.

Reading a symbolic value under an assignment requires exactly one of its options
to hold: options that overlap (two hold) or that miss a case (none holds) are
wrong values even where they happen to agree elsewhere. This guards the paths by
which an error or a case can silently vanish:

- a pure branch merged over a test that fails for some value must keep that
  failure (`merge.merged`);
- a branch on a test whose value is a failure somewhere must not count the
  failure as true (`_truthy`);
- a native lifted over symbolic arguments must keep the combinations on which it
  raises (`_lift`);
- `member` must return the tail at the first equal element only (`_member`).

The plans are run with branch merging on and off (`--no-merge`).
"""

from __future__ import annotations

import itertools
from typing import Any

import pytest

from seecer.cpl.errors import CplError
from seecer.cpl.expand import expand_program
from seecer.cpl.forms import Keyword
from seecer.cpl.interp import Interpreter
from seecer.cpl.reader import read_text
from seecer.symex.engine import NOT_HANDLED, SymbolicInterpreter
from seecer.symex.values import Expr, Failed, SymBool, SymChoice, atom

FAILED = object()  # what a failure reads as under an assignment

NUMS = (0, 1, 2, 3)
KEYS = (Keyword("P"), Keyword("Q"))

# (name, plan text, the values of each input of MAIN)
CASES: list[tuple[str, str, dict[str, tuple]]] = [
    (
        "lifted-division",
        "(defun main (a) (/ 6 a))",
        {"A": NUMS},
    ),
    (
        "lifted-two-arguments",
        "(defun main (a b) (list (/ a b) (- a b)))",
        {"A": NUMS, "B": NUMS},
    ),
    (
        "branch-on-a-failing-test",
        "(defun main (a) (if (< (/ 6 a) 3) :small :big))",
        {"A": NUMS},
    ),
    (
        "branch-on-a-failing-test-then-more",
        "(defun main (a b) (let ((x (if (> (/ 6 a) b) a b))) (list x (* x 2))))",
        {"A": NUMS, "B": NUMS},
    ),
    (
        "nested-branches-one-failing",
        "(defun main (a b) (if (eq a 0) (if (< (/ 6 b) 3) 1 2) (if (< b a) :lt :ge)))",
        {"A": NUMS, "B": NUMS},
    ),
    (
        "cond-with-a-failing-clause",
        "(defun main (a) (cond ((eq a 1) :one) ((> (/ 3 (- a 2)) 0) :pos) (t :neg)))",
        {"A": NUMS},
    ),
    (
        "not-of-a-failing-test",
        "(defun main (a) (if (not (< (/ 6 a) 3)) :x :y))",
        {"A": NUMS},
    ),
    (
        "member-with-duplicates",
        "(defun main (a b c) (member a (list b c a)))",
        {"A": KEYS, "B": KEYS, "C": KEYS},
    ),
    (
        "member-of-equal-candidates",
        "(defun main (a b c) (member a (list b c)))",
        {"A": KEYS, "B": KEYS, "C": KEYS},
    ),
    (
        "branch-on-member",
        "(defun main (a b c) (if (member a (list b c)) (length (member a (list b c))) 0))",
        {"A": KEYS, "B": KEYS, "C": KEYS},
    ),
    (
        "remove-symbolic",
        "(defun main (a b c) (remove a (list b c)))",
        {"A": KEYS, "B": KEYS, "C": KEYS},
    ),
]


def _holds(e: Expr, assignment: dict[Expr, bool]) -> bool:
    kind = e.kind
    if kind == "atom":
        return assignment[e]
    if kind == "const":
        return bool(e.arg)
    if kind == "not":
        return not _holds(e.arg, assignment)
    if kind == "and":
        return all(_holds(x, assignment) for x in e.arg)
    if kind == "or":
        return any(_holds(x, assignment) for x in e.arg)
    raise AssertionError(e)


def _option(value: SymChoice, assignment: dict[Expr, bool]) -> Any:
    """The one option of a choice that holds under the assignment."""
    held = [v for v, cond in value.options if _holds(cond, assignment)]
    assert len(held) == 1, f"{len(held)} options of {value.options} hold under {assignment}"
    return held[0]


def _read(value: Any, assignment: dict[Expr, bool]) -> Any:
    """A symbolic value read under the assignment (FAILED for a failure)."""
    if isinstance(value, SymBool):
        return True if _holds(value.expr, assignment) else None
    if isinstance(value, SymChoice):
        return _read(_option(value, assignment), assignment)
    if isinstance(value, Failed):
        return FAILED
    if isinstance(value, tuple):
        parts = tuple(_read(v, assignment) for v in value)
        return FAILED if FAILED in parts else parts
    return value


class _AssignmentOracle:
    """Decides every branch and choice as the assignment says."""

    def __init__(self, assignment: dict[Expr, bool]) -> None:
        self.assignment = assignment

    def truth(self, value: SymBool, span) -> bool:
        return _holds(value.expr, self.assignment)

    def choose(self, value: SymChoice, span) -> Any:
        return _option(value, self.assignment)


class _NoWorld:
    def perform(self, designator, step, span):
        raise AssertionError("no perform expected")

    def perform_options(self, options, step, span):
        raise AssertionError("no perform expected")

    def call_function(self, name, args, span):
        return NOT_HANDLED


def _input_atom(name: str, value: Any) -> Expr:
    return atom(("Input", (name, repr(value))))


def _assignments(inputs: dict[str, tuple]):
    """Every choice of one value per input, with its atoms' truth values."""
    names = list(inputs)
    for values in itertools.product(*(inputs[n] for n in names)):
        chosen = dict(zip(names, values, strict=True))
        truth = {_input_atom(n, v): chosen[n] == v for n in names for v in inputs[n]}
        yield [chosen[n] for n in names], truth


def _concrete(program, args: list[Any]) -> Any:
    try:
        return Interpreter(program, _NoWorld()).run("main", args).result
    except CplError:
        return FAILED


@pytest.mark.parametrize("merge", [True, False], ids=["merge", "no-merge"])
@pytest.mark.parametrize("name,text,inputs", CASES, ids=[c[0] for c in CASES])
def test_symbolic_agrees_with_concrete_on_every_assignment(
    name: str, text: str, inputs: dict[str, tuple], merge: bool
) -> None:
    program = expand_program(read_text(text))
    symbolic_args = [
        SymChoice("value", tuple((v, _input_atom(n, v)) for v in vs), f"input {n}")
        for n, vs in inputs.items()
    ]
    for args, assignment in _assignments(inputs):
        expected = _concrete(program, args)
        interp = SymbolicInterpreter(program, _NoWorld(), _AssignmentOracle(assignment))
        interp.merge_branches = merge
        try:
            result = _read(interp.run("main", symbolic_args).result, assignment)
        except CplError:
            result = FAILED
        shown = "error" if expected is FAILED else expected
        assert result == expected, f"{name} on {args}: symbolic {result!r}, concrete {shown!r}"


def test_the_cases_fail_somewhere_and_branch() -> None:
    """The oracle is not vacuous: the failing cases do fail on some assignment
    and succeed on others."""
    for name, text, inputs in CASES:
        program = expand_program(read_text(text))
        outcomes = [_concrete(program, args) for args, _ in _assignments(inputs)]
        if "fail" in name or "division" in name or "lifted" in name:
            assert FAILED in outcomes, name
        assert any(o is not FAILED for o in outcomes), name
        assert len({repr(o) for o in outcomes}) > 1, name


class _NoDecisions:
    def truth(self, value, span):
        raise AssertionError(f"a decision on {value}: the native should have been lifted")

    def choose(self, value, span):
        raise AssertionError(f"a choice of {value}: the native should have been lifted")


@pytest.mark.parametrize(
    "text,arity",
    [
        ("(defun main (a) (/ a 2))", 1),
        ("(defun main (a b) (- a b))", 2),
        ("(defun main (a b) (< (* a 2) b))", 2),
        ("(defun main (a) (list (1+ a) a))", 1),
    ],
)
def test_natives_over_symbolic_arguments_need_no_decision(text: str, arity: int) -> None:
    """A native applied to symbolic values is lifted over their options (one
    symbolic result), so the path does not split where the plan only computes."""
    program = expand_program(read_text(text))
    args = [
        SymChoice("value", tuple((v, _input_atom(n, v)) for v in NUMS), f"input {n}")
        for n in "AB"[:arity]
    ]
    result = SymbolicInterpreter(program, _NoWorld(), _NoDecisions()).run("main", args).result
    assert isinstance(result, (SymChoice, SymBool, tuple))


def test_a_native_failing_on_some_options_is_decided_at_the_call() -> None:
    """`(/ 6 a)` with 0 among a's values: the concrete interpreter raises at the
    call, so the symbolic one asks there whether the path takes the failing option
    (a value the plan throws away must not hide the error: issue 10)."""
    program = expand_program(read_text("(defun main (a) (let ((x (/ 6 a))) 1))"))
    args = [SymChoice("value", tuple((v, _input_atom("A", v)) for v in NUMS), "input A")]
    with pytest.raises(AssertionError, match="fails"):
        SymbolicInterpreter(program, _NoWorld(), _NoDecisions()).run("main", args)
