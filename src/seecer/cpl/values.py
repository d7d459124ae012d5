"""Runtime values of the concrete interpreter and their plain-data form.

NIL is `None`, T is `True`, numbers are `int` / `Fraction`, lists are non-empty tuples
(the empty list is NIL), keywords and quoted symbols are `Keyword` / `Symbol`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

from seecer.cpl.errors import CplError
from seecer.cpl.forms import Keyword, SList, Symbol, show

#: condition type -> parent type (CL and CPL); unknown types count as plan failures
CONDITION_PARENTS: dict[str, str] = {
    "SERIOUS-CONDITION": "CONDITION",
    "ERROR": "SERIOUS-CONDITION",
    "TYPE-ERROR": "ERROR",
    "SIMPLE-ERROR": "ERROR",
    "SIMPLE-CONDITION": "CONDITION",
    "WARNING": "CONDITION",
    "SIMPLE-WARNING": "WARNING",
    "ARITHMETIC-ERROR": "ERROR",
    "DIVISION-BY-ZERO": "ARITHMETIC-ERROR",
    "CONTROL-ERROR": "ERROR",
    "PROGRAM-ERROR": "ERROR",
    "CELL-ERROR": "ERROR",
    "UNBOUND-VARIABLE": "CELL-ERROR",
    "UNDEFINED-FUNCTION": "CELL-ERROR",
    "CASE-FAILURE": "TYPE-ERROR",
    "PLAN-FAILURE": "SERIOUS-CONDITION",
    "SIMPLE-PLAN-FAILURE": "PLAN-FAILURE",
    "COMPOSITE-FAILURE": "PLAN-FAILURE",
}


def condition_type(form: Any) -> str:
    """A handler clause's condition type: a symbol, T (any condition) or `(or ...)`
    of those, kept as the names joined by `|` (which no symbol is read with)."""
    if isinstance(form, Symbol) and form.name != "NIL":
        return "CONDITION" if form.name == "T" else form.name
    if isinstance(form, SList) and len(form.items) > 1:
        head = form.items[0]
        if isinstance(head, Symbol) and head.name == "OR":
            return "|".join(condition_type(item) for item in form.items[1:])
    raise CplError(f"expected a condition type, got {show(form)}", form.span)


def condition_isa(ctype: str, ancestor: str) -> bool:
    """Whether a condition of type `ctype` is handled by a clause for `ancestor`
    (`A|B`: either)."""
    if "|" in ancestor:
        return any(condition_isa(ctype, a) for a in ancestor.split("|"))
    seen = set()
    current: str | None = ctype
    while current is not None and current not in seen:
        if current == ancestor:
            return True
        seen.add(current)
        if current == "CONDITION":
            return False
        current = CONDITION_PARENTS.get(current, "PLAN-FAILURE")
    return False


@dataclass(frozen=True)
class Vec3:
    """A cl-transforms 3d-vector."""

    x: Any
    y: Any
    z: Any


@dataclass(frozen=True)
class Quaternion:
    """A cl-transforms quaternion."""

    x: Any
    y: Any
    z: Any
    w: Any


IDENTITY_ROTATION = Quaternion(0, 0, 0, 1)


@dataclass(frozen=True)
class Pose:
    """A pose; `frame` and `stamp` are set for pose-stamped."""

    origin: Vec3
    orientation: Quaternion = IDENTITY_ROTATION
    frame: str | None = None
    stamp: Any = None


@dataclass(frozen=True)
class DesignatorValue:
    """A designator at run time: kind and (key name, value) properties in order."""

    kind: str
    props: tuple[tuple[str, Any], ...]

    def get(self, key: str) -> Any:
        """The value of the first property `key` (upper-case name), or None."""
        for name, value in self.props:
            if name == key:
                return value
        return None

    def to_plain(self) -> dict[str, Any]:
        """`{"kind": "action", "type": ":GOING", "target": {...}}`: keys in lower case."""
        out: dict[str, Any] = {"kind": self.kind}
        for name, value in self.props:
            out.setdefault(name.lower(), to_plain(value))
        return out


@dataclass(frozen=True)
class DottedList:
    """An improper list `(a b . c)`: `items` (at least one) and a tail that is not a list."""

    items: tuple[Any, ...]
    tail: Any


def make_cons(head: Any, rest: Any) -> Any:
    """`(cons head rest)`: a tuple when `rest` is a list, else a `DottedList`."""
    if rest is None:
        return (head,)
    if isinstance(rest, tuple):
        return (head, *rest)
    if isinstance(rest, DottedList):
        return DottedList((head, *rest.items), rest.tail)
    return DottedList((head,), rest)


def dotted_cdr(value: DottedList) -> Any:
    """The CDR of an improper list."""
    if len(value.items) == 1:
        return value.tail
    return DottedList(value.items[1:], value.tail)


@dataclass(frozen=True)
class Failure:
    """A signalled condition: its type, message and the extra arguments of `fail`."""

    type: str
    message: str = ""
    args: tuple[Any, ...] = ()
    children: tuple[Failure, ...] = field(default=())


def to_plain(value: Any) -> Any:
    """Plain data for traces: keywords as ":NAME", symbols as "'NAME", designators as dicts."""
    if isinstance(value, Keyword):
        return f":{value.name}"
    if isinstance(value, Symbol):
        return f"'{value.name}"
    if isinstance(value, DesignatorValue):
        return value.to_plain()
    if isinstance(value, tuple):
        return tuple(to_plain(v) for v in value)
    return value


def from_plain(value: Any) -> Any:
    """The inverse of `to_plain` for values a `World` returns."""
    if isinstance(value, dict) and "kind" in value:
        props = tuple((k.upper(), from_plain(v)) for k, v in value.items() if k != "kind")
        return DesignatorValue(value["kind"], props)
    if isinstance(value, str) and value.startswith(":") and len(value) > 1:
        return Keyword(value[1:].upper())
    if isinstance(value, list | tuple):
        return tuple(from_plain(v) for v in value) or None
    if isinstance(value, float):
        return Fraction(repr(value))
    return value


def lisp_text(value: Any, escape: bool = True) -> str:
    """A value printed like Lisp (`~s` when `escape`, else `~a`)."""
    if value is None:
        return "NIL"
    if value is True:
        return "T"
    if isinstance(value, Fraction):
        return str(value.numerator) if value.denominator == 1 else repr(float(value))
    if isinstance(value, str):
        return '"' + value.replace('"', '\\"') + '"' if escape else value
    if isinstance(value, Keyword):
        return str(value) if escape else value.name  # `~a` prints no colon
    if isinstance(value, Symbol):
        return str(value)
    if isinstance(value, tuple):
        return "(" + " ".join(lisp_text(v, escape) for v in value) + ")"
    if isinstance(value, DottedList):
        items = " ".join(lisp_text(v, escape) for v in value.items)
        return f"({items} . {lisp_text(value.tail, escape)})"
    if isinstance(value, DesignatorValue):
        props = " ".join(f"({k} {lisp_text(v, escape)})" for k, v in value.props)
        return f"#<{value.kind.upper()}-DESIGNATOR ({props})>"
    if isinstance(value, Vec3):
        return f"#<3D-VECTOR ({lisp_text(value.x)} {lisp_text(value.y)} {lisp_text(value.z)})>"
    if isinstance(value, Failure):
        if not escape and value.message:
            return value.message  # `~a` of a condition is its report
        return f"#<{value.type} {value.message}>"
    return str(value)


# ---------------------------------------------------------------- CPL fluents


class Fluent:
    """`cpl:make-fluent`: a mutable cell (in a sequential run only the plan changes it)."""

    def __init__(self, name: object, value: object) -> None:
        self.name = name
        self.value = value

    def __repr__(self) -> str:
        return f"#<FLUENT {self.name}>"


class FluentNet:
    """A fluent network (`fl-funcall`, `fl-and`, `(< fluent x)`, `pulsed`, ...): its value,
    read with `value`, is `fn` applied to the current values of `args` (fluents are read,
    other values are themselves).  The interpreter computes it (`fn` may be plan code)."""

    def __init__(self, fn: object, args: tuple[object, ...]) -> None:
        self.fn = fn
        self.args = args

    def __repr__(self) -> str:
        return "#<FLUENT-NET>"


#: Operators CPL makes fluent-aware (`cpl` shadows them): given a fluent, they return a
#: fluent network.
FLUENT_OPERATORS = frozenset({"<", ">", "=", "+", "-", "*", "/", "EQ", "EQL", "NOT"})


def is_fluent(x: object) -> bool:
    return isinstance(x, Fluent | FluentNet)
