"""Concrete implementations of every builtin in `builtins.BUILTINS`."""

from __future__ import annotations

from collections.abc import Callable
from fractions import Fraction
from typing import Any

from seecer.cpl.forms import Keyword, Symbol
from seecer.cpl.values import (
    IDENTITY_ROTATION,
    DesignatorValue,
    DottedList,
    Pose,
    Quaternion,
    Vec3,
    dotted_cdr,
    make_cons,
)


class NativeError(Exception):
    """A builtin applied to values it does not accept (the interpreter adds the span)."""


def shown(value: Any) -> str:
    """A value as an error message shows it: printed like Lisp, never a Python repr."""
    from seecer.cpl.values import Failure, lisp_text

    lisp = (type(None), bool, int, Fraction, str, Keyword, Symbol, tuple, DesignatorValue, Vec3)
    if isinstance(value, lisp + (Failure,)):
        return lisp_text(value)
    origin = getattr(value, "origin", None)
    if origin:
        return f"a symbolic value ({origin})"
    return f"#<{type(value).__name__.upper()}>"


def lisp_list(items: Any) -> tuple | None:
    """A Lisp list from Python items: NIL when empty."""
    items = tuple(items)
    return items or None


def as_list(value: Any) -> tuple:
    """The items of a Lisp list (NIL is empty)."""
    if value is None:
        return ()
    if isinstance(value, tuple):
        return value
    raise NativeError(f"not a list: {shown(value)}")


def truth(flag: bool) -> bool | None:
    """Lisp T / NIL."""
    return True if flag else None


def truthy(value: Any) -> bool:
    """Everything but NIL is true."""
    return value is not None and value is not False and value != ()


def _num(value: Any) -> int | Fraction:
    if isinstance(value, bool) or not isinstance(value, int | Fraction):
        raise NativeError(f"not a number: {shown(value)}")
    return value


def _norm(value: int | Fraction) -> int | Fraction:
    return value.numerator if isinstance(value, Fraction) and value.denominator == 1 else value


def eql(a: Any, b: Any) -> bool:
    """EQL/EQUAL on values (T is not 1)."""
    if isinstance(a, bool) or isinstance(b, bool):
        return a is b
    if isinstance(a, tuple) and isinstance(b, tuple):
        return len(a) == len(b) and all(eql(x, y) for x, y in zip(a, b, strict=True))
    return bool(a == b)


def _plus(*xs: Any) -> Any:
    return _norm(sum((_num(x) for x in xs), start=0))


def _minus(first: Any, *xs: Any) -> Any:
    if not xs:
        return _norm(-_num(first))
    return _norm(_num(first) - sum(_num(x) for x in xs))


def _times(*xs: Any) -> Any:
    out: int | Fraction = 1
    for x in xs:
        out *= _num(x)
    return _norm(out)


def _divisor(value: Any) -> int | Fraction:
    """A number to divide by: zero is the run-time error `division by zero`, the one
    check every dividing builtin (`/`, `MOD`) goes through."""
    n = _num(value)
    if n == 0:
        raise NativeError("division by zero")
    return n


def _divide(first: Any, *xs: Any) -> Any:
    nums = [Fraction(_num(first))] if xs else [Fraction(1), Fraction(_num(first))]
    out = nums[0]
    for x in [*nums[1:], *xs]:
        out /= _divisor(x)
    return _norm(out)


def _mod(a: Any, b: Any) -> Any:
    """MOD: the result has the divisor's sign, as Python's `%`."""
    return _norm(_num(a) % _divisor(b))


def _chain(test: Callable[[Any, Any], bool]) -> Callable[..., Any]:
    def compare(*xs: Any) -> Any:
        nums = [_num(x) for x in xs]
        return truth(all(test(a, b) for a, b in zip(nums, nums[1:], strict=False)))

    return compare


def _all_different(*xs: Any) -> Any:
    nums = [_num(x) for x in xs]
    return truth(len(set(nums)) == len(nums))


def _nth(i: Any, lst: Any) -> Any:
    items = as_list(lst)
    index = _num(i)
    return items[index] if isinstance(index, int) and 0 <= index < len(items) else None


def _cons(a: Any, b: Any) -> Any:
    if b is None or isinstance(b, tuple | DottedList | int | Fraction | str | Keyword | Symbol):
        return make_cons(a, b)
    # anything else (a symbolic list, say) is for the caller to handle
    raise NativeError(f"CONS onto a value that is not a list or an atom: {b!r}")


def _car(x: Any) -> Any:
    if isinstance(x, DottedList):
        return x.items[0]
    return as_list(x)[0] if as_list(x) else None


def _cdr(x: Any) -> Any:
    if isinstance(x, DottedList):
        return dotted_cdr(x)
    return lisp_list(as_list(x)[1:])


def _append(*lists: Any) -> Any:
    return lisp_list(item for lst in lists for item in as_list(lst))


def _member(x: Any, lst: Any) -> Any:
    items = as_list(lst)
    for i, item in enumerate(items):
        if eql(x, item):
            return items[i:]
    return None


def _assoc(key: Any, alist: Any) -> Any:
    for entry in as_list(alist):
        if entry is not None and eql(_car(entry), key):
            return entry
    return None


def _length(x: Any) -> int:
    return len(x) if isinstance(x, str) else len(as_list(x))


def _desig(d: Any) -> DesignatorValue:
    if not isinstance(d, DesignatorValue):
        raise NativeError(f"not a designator: {shown(d)}")
    return d


def _prop_value(d: Any, key: Any) -> Any:
    if not isinstance(key, Keyword | Symbol):
        raise NativeError(f"designator key must be a keyword: {shown(key)}")
    return _desig(d).get(key.name)


def _copy_designator(d: Any, key: Any = None, new: Any = None) -> Any:
    old = _desig(d)
    if key is None and new is None:
        return old
    if key != Keyword("NEW-DESCRIPTION"):
        raise NativeError("COPY-DESIGNATOR takes :NEW-DESCRIPTION")
    updates: list[tuple[str, Any]] = []
    for entry in as_list(new):
        items = as_list(entry)
        if len(items) != 2 or not isinstance(items[0], Keyword | Symbol):
            raise NativeError(f"bad property {shown(entry)} in :NEW-DESCRIPTION")
        updates.append((items[0].name, items[1]))
    names = {n for n, _ in updates}
    return DesignatorValue(old.kind, (*updates, *((n, v) for n, v in old.props if n not in names)))


def _field(name: str) -> Callable[[Any], Any]:
    def get(value: Any) -> Any:
        if not hasattr(value, name) or not isinstance(value, Vec3 | Quaternion):
            raise NativeError(f"{name.upper()} of {shown(value)}")
        return getattr(value, name)

    return get


def _pose_part(name: str) -> Callable[[Any], Any]:
    def get(value: Any) -> Any:
        if not isinstance(value, Pose):
            raise NativeError(f"not a pose: {shown(value)}")
        return getattr(value, name)

    return get


def _vec(x: Any, y: Any, z: Any) -> Vec3:
    return Vec3(_num(x), _num(y), _num(z))


def _quat(x: Any, y: Any, z: Any, w: Any) -> Quaternion:
    return Quaternion(_num(x), _num(y), _num(z), _num(w))


def _pose(origin: Any, orientation: Any) -> Pose:
    if not isinstance(origin, Vec3) or not isinstance(orientation, Quaternion):
        raise NativeError("MAKE-POSE needs a 3d-vector and a quaternion")
    return Pose(origin, orientation)


def _pose_stamped(frame: Any, stamp: Any, origin: Any, orientation: Any) -> Pose:
    if not isinstance(frame, str):
        raise NativeError(f"frame must be a string: {shown(frame)}")
    return Pose(_pose(origin, orientation).origin, orientation, frame, stamp)


def _predicate(test: Callable[[Any], bool]) -> Callable[[Any], Any]:
    return lambda x: truth(test(x))


def _is_num(x: Any) -> bool:
    return isinstance(x, int | Fraction) and not isinstance(x, bool)


NATIVES: dict[str, Callable[..., Any]] = {
    "LIST": lambda *xs: lisp_list(xs),
    "CONS": _cons,
    "CAR": _car,
    "CDR": _cdr,
    "FIRST": lambda x: _nth(0, x),
    "SECOND": lambda x: _nth(1, x),
    "THIRD": lambda x: _nth(2, x),
    "REST": _cdr,
    "LAST": lambda x: lisp_list(as_list(x)[-1:]),
    "NTH": _nth,
    "APPEND": _append,
    "REVERSE": lambda x: lisp_list(reversed(as_list(x))),
    "LENGTH": _length,
    "MEMBER": _member,
    "REMOVE": lambda x, lst: lisp_list(i for i in as_list(lst) if not eql(x, i)),
    "ASSOC": _assoc,
    "NULL": _predicate(lambda x: not truthy(x)),
    "ENDP": _predicate(lambda x: not as_list(x)),
    "LISTP": _predicate(lambda x: x is None or isinstance(x, tuple | DottedList)),
    "CONSP": _predicate(lambda x: isinstance(x, tuple | DottedList) and bool(x)),
    "NOT": _predicate(lambda x: not truthy(x)),
    "EQ": lambda a, b: truth(eql(a, b)),
    "EQL": lambda a, b: truth(eql(a, b)),
    "EQUAL": lambda a, b: truth(eql(a, b)),
    "NUMBERP": _predicate(_is_num),
    "SYMBOLP": _predicate(lambda x: x is None or x is True or isinstance(x, Keyword | Symbol)),
    "KEYWORDP": _predicate(lambda x: isinstance(x, Keyword)),
    "STRINGP": _predicate(lambda x: isinstance(x, str)),
    "ZEROP": _predicate(lambda x: _num(x) == 0),
    "PLUSP": _predicate(lambda x: _num(x) > 0),
    "MINUSP": _predicate(lambda x: _num(x) < 0),
    "IDENTITY": lambda x: x,
    "+": _plus,
    "-": _minus,
    "*": _times,
    "/": _divide,
    "<": _chain(lambda a, b: a < b),
    ">": _chain(lambda a, b: a > b),
    "<=": _chain(lambda a, b: a <= b),
    ">=": _chain(lambda a, b: a >= b),
    "=": _chain(lambda a, b: a == b),
    "/=": _all_different,
    "MIN": lambda *xs: min(_num(x) for x in xs),
    "MAX": lambda *xs: max(_num(x) for x in xs),
    "ABS": lambda x: abs(_num(x)),
    "1+": lambda x: _num(x) + 1,
    "1-": lambda x: _num(x) - 1,
    "MOD": _mod,
    "DESIG-PROP-VALUE": _prop_value,
    "COPY-DESIGNATOR": _copy_designator,
    "MAKE-3D-VECTOR": _vec,
    "MAKE-QUATERNION": _quat,
    "MAKE-IDENTITY-ROTATION": lambda: IDENTITY_ROTATION,
    "MAKE-POSE": _pose,
    "MAKE-IDENTITY-POSE": lambda: Pose(Vec3(0, 0, 0)),
    "MAKE-POSE-STAMPED": _pose_stamped,
    "X": _field("x"),
    "Y": _field("y"),
    "Z": _field("z"),
    "W": _field("w"),
    "TRANSLATION": _pose_part("origin"),
    "ORIGIN": _pose_part("origin"),
    "ORIENTATION": _pose_part("orientation"),
    "ROTATION": _pose_part("orientation"),
    "FRAME-ID": _pose_part("frame"),
}
