"""Merging the two sides of a branch into one symbolic value (no path split).

An `if` whose test is symbolic and whose branches only compute a value (no
perform, no assignment, no loop, no non-local exit, no failure) need not split
the path: both branches are evaluated and the result is a `SymChoice` whose
options carry the test's condition ("veritesting", Avgerinos et al. 2014). The
merge is exact: in every model the merged value is the value of the branch the
test selects there. So `(cond ((>= (y place) 0.8) pose-a) ...)` gives one path
with a symbolic pose instead of one path per pose.

`pure` is the static half (which expressions qualify); the interpreter does the
dynamic half: a branch that would need a decision of its own, or fails, is not
merged (the path splits as before, so an error is only raised where it can
really happen).

`mergeable` is the wider static test for sides that also assign variables
(`setq`/`setf` of a variable, loops, blocks): the interpreter runs each side
speculatively with an undo log of its writes, restores the environment after
each, and joins the two by giving every written variable a guarded value (the
side's value under the side's condition, `joined`): a value summary in the
sense of MultiSE (Sen et al., FSE 2015), never an if-then-else over states.
"""

from __future__ import annotations

from typing import Any

from seecer.cpl import core as c
from seecer.cpl.lispnatives import IMPURE
from seecer.symex.values import FALSE, TRUE, Expr, Failed, SymBool, SymChoice, conj, disj, negation

# Natives that change an object in place (a speculative side could not be undone):
# those `IMPURE` names, and setting a CRAM fluent's value.
_MUTATING = IMPURE | {"%SETF-VALUE"}

# Forms whose evaluation only computes a value from their parts.
_VALUE_FORMS = (c.Const, c.VarRef, c.FunctionRef, c.Lambda)


class Unmergeable(Exception):
    """Raised inside a speculative branch: it needs a decision, or it failed."""


def _memoized(e: c.Expr, program: c.Program, memo: dict[int, bool], check) -> bool:
    """`check(e, program, memo)`, once per expression; while it runs, `e` counts as
    failing the check, so a recursive call does not qualify (it might not terminate)."""
    key = id(e)
    known = memo.get(key)
    if known is not None:
        return known
    memo[key] = False
    result = check(e, program, memo)
    memo[key] = result
    return result


def pure(e: c.Expr, program: c.Program, memo: dict[int, bool]) -> bool:
    """Does evaluating `e` only compute a value (calls to pure natives and to
    non-recursive pure user functions included)?"""
    return _memoized(e, program, memo, _pure)


def _pure(e: c.Expr, program: c.Program, memo: dict[int, bool]) -> bool:
    if isinstance(e, _VALUE_FORMS):
        return True
    if isinstance(e, c.If):
        return all(pure(x, program, memo) for x in (e.test, e.then, e.else_))
    if isinstance(e, c.Seq):
        return all(pure(x, program, memo) for x in e.exprs)
    if isinstance(e, c.Let):
        return all(pure(x, program, memo) for _, x in e.bindings) and pure(e.body, program, memo)
    if isinstance(e, c.Block):  # a function's body; a return-from in it is not pure
        return pure(e.body, program, memo)
    if isinstance(e, c.Designator):
        return all(pure(x, program, memo) for _, x in e.props)
    if isinstance(e, c.Call):
        if not isinstance(e.fn, str) or not all(pure(a, program, memo) for a in e.args):
            return False
        fn = program.functions.get(e.fn)
        if fn is None:
            return e.fn not in _MUTATING  # a native (a function of its arguments) or DEC function
        return pure(fn.body, program, memo) and all(
            pure(d, program, memo) for _, d in fn.params.optional
        )
    return False  # set, loop, block/return, perform, plan forms, fail, print


def mergeable(e: c.Expr, program: c.Program, memo: dict[int, bool]) -> bool:
    """Does evaluating `e` do nothing but compute values and assign variables (no
    perform, no plan form, no print, no external or impure call, no call of a function value)?
    Loops and blocks qualify: a loop test that is symbolic, or a `return-from`
    that leaves the side, is refused where it happens (the branch then splits)."""
    return _memoized(e, program, memo, _mergeable)


def performing(e: c.Expr, program: c.Program, memo: dict[int, bool]) -> bool:
    """`mergeable`, and performs allowed too: a side that performs actions can be
    merged with one that performs fewer when the environment cannot see an empty
    timepoint (the shorter side is padded with empty ones; see `seecer.dec.stutter`).
    Which performs qualify is decided where they run: a designator that is not
    concrete, or a perform under a monitor, is refused there (the branch splits)."""
    return _memoized(e, program, memo, _performing)


def _performing(e: c.Expr, program: c.Program, memo: dict[int, bool]) -> bool:
    return _mergeable(e, program, memo, performing)


def _mergeable(e: c.Expr, program: c.Program, memo: dict[int, bool], rec=None) -> bool:
    rec = rec or mergeable

    def ok(x: c.Expr) -> bool:
        return rec(x, program, memo)

    if isinstance(e, c.Perform) and rec is performing:
        return ok(e.designator)

    if isinstance(e, _VALUE_FORMS):
        return True
    if isinstance(e, c.SetVar):
        return ok(e.expr)
    if isinstance(e, c.If):
        return ok(e.test) and ok(e.then) and ok(e.else_)
    if isinstance(e, c.Seq):
        return all(ok(x) for x in e.exprs)
    if isinstance(e, c.Let):
        return all(ok(x) for _, x in e.bindings) and ok(e.body)
    if isinstance(e, c.Block):
        return ok(e.body)
    if isinstance(e, c.ReturnFrom):
        return ok(e.value)
    if isinstance(e, c.Loop):
        return ok(e.test) and ok(e.body) and ok(e.step)
    if isinstance(e, c.Designator):
        return all(ok(x) for _, x in e.props)
    if isinstance(e, c.Call):
        if not isinstance(e.fn, str) or not all(ok(a) for a in e.args):
            return False
        if e.fn in program.externals:
            return False  # its value is opaque, a bound one may perform
        fn = program.functions.get(e.fn)
        if fn is None:
            return e.fn not in _MUTATING
        return ok(fn.body) and all(ok(d) for _, d in fn.params.optional)
    return False  # perform, plan forms, fail, print, apply, multiple values


def options_of(value: Any) -> list[tuple[Any, Expr]]:
    """A value as (plain value, condition) options."""
    if isinstance(value, SymChoice):
        return list(value.options)
    if isinstance(value, SymBool):
        return [(True, value.expr), (None, negation(value.expr))]
    return [(value, TRUE)]


def merged(test: Any, then_value: Any, else_value: Any) -> list[tuple[Any, Expr]]:
    """The options of `(if test then else)` from the options of its sides; a test
    value that is a failure somewhere stays a failure there."""
    true_cond, false_cond, failures = _test_conditions(test)
    out = [(v, conj((true_cond, cond))) for v, cond in options_of(then_value)]
    out += [(v, conj((false_cond, cond))) for v, cond in options_of(else_value)]
    return out + failures


def joined(test: Any, then_value: Any, else_value: Any) -> list[tuple[Any, Expr]]:
    """The options of a variable after `(if test ...)` from its value at the end of
    each side (a side that did not assign it leaves the value it had); the test
    must have no failure option (the branch splits on such a test)."""
    if failures_of(test):
        raise Unmergeable()
    return merged(test, then_value, else_value)


def failures_of(test: Any) -> list[tuple[Any, Expr]]:
    """The failure options of a symbolic test value."""
    return _test_conditions(test)[2]


def guarded(
    test: Any, then_failed: list[tuple[Any, Expr]], else_failed: list[tuple[Any, Expr]]
) -> list[tuple[Any, Expr]]:
    """Failures met while evaluating the sides of `(if test ...)`, each under the
    condition that its side is the one taken."""
    true_cond, false_cond, _ = _test_conditions(test)
    out = [(v, conj((true_cond, cond))) for v, cond in then_failed]
    out += [(v, conj((false_cond, cond))) for v, cond in else_failed]
    return [(v, cond) for v, cond in out if cond is not FALSE]


def when_true(test: Any) -> Expr:
    """The condition under which a merged branch's symbolic test is true."""
    return _test_conditions(test)[0]


def when_false(test: Any) -> Expr:
    """The condition under which a merged branch's symbolic test is false."""
    return _test_conditions(test)[1]


def _test_conditions(value: Any) -> tuple[Expr, Expr, list[tuple[Any, Expr]]]:
    """When a symbolic test value is true, when false, and its failure options."""
    if isinstance(value, SymBool):
        return value.expr, negation(value.expr), []
    true, false, failures = [], [], []
    for v, cond in value.options:
        if isinstance(v, Failed):
            failures.append((v, cond))
        elif v is None or v is False:
            false.append(cond)
        else:
            true.append(cond)
    return disj(true), disj(false), failures
