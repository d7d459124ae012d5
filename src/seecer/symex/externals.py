"""Externals in a symbolic run: functions and globals the plan's files do not define.

A call of an external returns an `Opaque` value that stands for *any* value: it has no
effect on the environment, and it may be stored, passed on, put into lists and given to
other externals freely.  A branch on it explores both sides (the value is NIL on one,
something else on the other; the same value is decided once per path).  Wherever the
plan needs to know more (a built-in that looks at it, a perform whose designator holds
it), the path is cut with `ExternalCut`, which the verifier reports as Unknown, naming
the external and where its value was needed.  A pure built-in that only computes a
value (arithmetic, comparison, a predicate, a string or pose function: `DERIVED`) given
an external's value returns a fresh external value instead (`derive`): its result may
be anything too, so a branch on it explores both sides.  That value is assumed to be
of the type the built-in takes: a type error on it is not a path of its own.
So a plan whose behaviour depends on an external is never Safe when some value of the
external breaks a property: that value's side is explored (Unsafe), or the path is cut
(Unknown).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from seecer.cpl.errors import StepLimit
from seecer.cpl.values import DesignatorValue, DottedList, Pose, Vec3
from seecer.errors import Span

#: Built-ins that only build data: an opaque argument is just stored.
CONSTRUCTORS = frozenset({"LIST", "LIST*", "CONS", "IDENTITY", "VECTOR"})
#: Built-ins that take lists apart without looking at their elements: an opaque value
#: inside a list argument is passed on; only an argument that is itself opaque matters.
STRUCTURAL = frozenset(
    {"CAR", "CDR", "FIRST", "SECOND", "THIRD", "REST", "LAST", "NTH", "LENGTH", "REVERSE"}
    | {"APPEND", "ENDP", "NULL", "LISTP", "CONSP", "%PICKED-NTH"}
)
#: Pure built-ins that compute a value and call no function given to them: on an
#: external's value their result is a fresh external value (`derive`), as it may be
#: anything.  (FIND, MEMBER, REMOVE, ... are not here: their :test / :key may be plan
#: functions that perform.)
DERIVED = frozenset(
    {"*", "+", "-", "/", "1+", "1-", "ABS", "ACOS", "ASIN", "ATAN", "COS", "SIN", "TAN"}
    | {"EXP", "EXPT", "LOG", "SQRT", "ISQRT", "FLOOR", "CEILING", "ROUND", "TRUNCATE"}
    | {"MOD", "REM", "SIGNUM", "GCD", "LCM", "FLOAT", "MAX", "MIN"}
    | {"<", "<=", "=", ">", ">=", "/="}
    | {"ZEROP", "PLUSP", "MINUSP", "EVENP", "ODDP", "NUMBERP", "INTEGERP", "FLOATP"}
    | {"REALP", "RATIONALP", "STRINGP", "SYMBOLP", "KEYWORDP", "ATOM", "NOT", "NULL"}
    | {"EQ", "EQL", "EQUAL", "EQUALP", "TREE-EQUAL", "STRING=", "STRING-EQUAL"}
    | {"STRING<", "STRING>", "STRING", "STRING-UPCASE", "STRING-DOWNCASE", "SYMBOL-NAME"}
    | {"PRINC-TO-STRING", "PRIN1-TO-STRING", "WRITE-TO-STRING", "PARSE-INTEGER"}
    | {"X", "Y", "Z", "W", "ORIGIN", "ORIENTATION", "TRANSLATION", "ROTATION", "FRAME-ID"}
    | {"MAKE-3D-VECTOR", "MAKE-QUATERNION", "MAKE-POSE", "MAKE-POSE-STAMPED"}
    # CPL fluents: an external's value read as a fluent may be anything (another thread
    # changes it); waiting for it ends when it becomes true
    | {"VALUE", "WAIT-FOR", "%FL-AND", "%FL-OR"}
)
#: Built-ins of `DERIVED` and `STRUCTURAL` that accept a value of any type: every
#: other one may reject an external's value (a run-time error where it does).
TOTAL = frozenset(
    {"NUMBERP", "INTEGERP", "FLOATP", "REALP", "RATIONALP", "STRINGP", "SYMBOLP", "KEYWORDP"}
    | {"ATOM", "NOT", "NULL", "LISTP", "CONSP", "EQ", "EQL", "EQUAL", "EQUALP", "TREE-EQUAL"}
    | {"PRINC-TO-STRING", "PRIN1-TO-STRING", "WRITE-TO-STRING", "VALUE", "WAIT-FOR"}
    | {"%FL-AND", "%FL-OR"}
    | {"%PICKED-NTH"}  # a projection's picked parameters: a list by CRAM's contract
)


def assumed_type(name: str, value: Opaque, span: Span | None) -> str | None:
    """The assumption a derived value rests on: that the external's value suits the
    built-in `name` (None for a built-in that takes any value)."""
    if name in TOTAL:
        return None
    root = value.name.split(" via ")[0]
    where = f"{span}: " if span is not None else ""
    return (
        f"{where}the value of external {root} is assumed to suit {name.lower()}"
        " (a value it rejects would be a run-time error there)"
    )


@dataclass(frozen=True)
class Opaque:
    """The value of an external's call: could be anything."""

    name: str  # the external, as the plan names it
    span: Span | None = field(default=None, compare=False)
    serial: int = 0  # which call of an external in the run made it
    source: Opaque | None = field(default=None, compare=False, repr=False)  # derived from

    def __str__(self) -> str:
        return f"#<value of external {self.name.lower()}>"


class ExternalCut(StepLimit):
    """A path needs the value of an external: it is cut (verdict Unknown)."""


def cut(value: Opaque, need: str, span: Span | None) -> ExternalCut:
    """The exception for needing `value` (what for: `need`) at `span`."""
    where = f" at {span}" if span is not None else ""
    first = f" (called at {value.span})" if value.span is not None else ""
    return ExternalCut(
        f"a path depends on the external {value.name.lower()}{first}: {need}{where}", span
    )


def find_opaque(value: Any, depth: int = 0) -> Opaque | None:
    """An opaque value inside `value` (lists, designators, poses), or None."""
    if isinstance(value, Opaque):
        return value
    if depth > 50:
        return None
    if isinstance(value, tuple):
        for v in value:
            found = find_opaque(v, depth + 1)
            if found is not None:
                return found
    elif isinstance(value, DottedList):
        return find_opaque((*value.items, value.tail), depth + 1)
    elif isinstance(value, DesignatorValue):
        return find_opaque(tuple(v for _, v in value.props), depth + 1)
    elif isinstance(value, Vec3):
        return find_opaque((value.x, value.y, value.z), depth + 1)
    elif isinstance(value, Pose):
        return find_opaque((value.origin,), depth + 1)
    return None


def derive(name: str, args: list[Any], serial: int) -> Opaque | None:
    """The fresh external value (numbered `serial`) a `DERIVED` built-in returns when
    an argument holds an external's value (a `STRUCTURAL` one: when an argument is
    one), else None."""
    if name in STRUCTURAL:  # a list function on an external's value itself
        found = next((a for a in args if isinstance(a, Opaque)), None)
    elif name in DERIVED:
        found = find_opaque(tuple(args))
    else:
        return None
    if found is None:
        return None
    root = found.name.split(" via ")[0]  # the external the value comes from
    return Opaque(f"{root} via {name}", found.span, serial, found)


def check_native_args(name: str, args: list[Any], span: Span | None) -> None:
    """Cut the path when the built-in `name` would look at an opaque argument."""
    if name in CONSTRUCTORS:
        return
    for arg in args:
        found = arg if isinstance(arg, Opaque) else None
        if name not in STRUCTURAL:
            found = find_opaque(arg)
        if found is not None:
            raise cut(found, f"its value is given to {name.lower()}", span)
