"""The symbolic interpreter's concretization: a value the oracle picks is concrete
all the way down (an option of a choice may be a list of other symbolic values).

Regression: with the option returned as it was, a concrete native then compared a
`SymChoice` object with a place by identity, so `(remove place occupied)` kept a
place the plan had left and Shelf Filling with four objects was wrongly Unsafe
(tests/test_supermarket_verify.py has that instance).
"""

from __future__ import annotations

from seecer.cpl.forms import Keyword
from seecer.symex.engine import SymbolicInterpreter, is_symbolic
from seecer.symex.values import TRUE, SymChoice, atom


class _FirstOption:
    def truth(self, value, span):
        return True

    def choose(self, value, span):
        return value.options[0][0]


class _NoWorld:
    def perform(self, designator, step, span):
        raise AssertionError("no perform expected")

    def call_function(self, name, args, span):
        from seecer.symex.engine import NOT_HANDLED

        return NOT_HANDLED


def _deep_symbolic(value) -> bool:
    if is_symbolic(value):
        return True
    return isinstance(value, tuple) and any(_deep_symbolic(v) for v in value)


def test_a_chosen_list_is_concrete_inside() -> None:
    from seecer.cpl.core import Program

    a, b = Keyword("A"), Keyword("B")
    place = SymChoice("place", ((a, atom(("P", (1,)))), (b, atom(("P", (2,))))), "place")
    lists = SymChoice("value", (((b, place), TRUE),), "occupied")
    interp = SymbolicInterpreter(Program({}), _NoWorld(), _FirstOption())
    value = interp.concrete(lists, None)
    assert value == (b, a)
    assert not _deep_symbolic(value)
