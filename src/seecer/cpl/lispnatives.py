"""The Common Lisp functions CRAM plans call beyond `natives.py`, and their run-time data.

Importing this module registers every function here in `natives.NATIVES` (how it is
computed) and `builtins.BUILTINS` (its arity, checked at expansion); names starting
with `%` are the helpers the expander's lowerings call.

Two tables tell the symbolic interpreter how to treat a native:

- `PASS_THROUGH`: natives that store, move or read mutable data (hash tables,
  instances, lambda-list helpers).  Only the argument positions listed are made
  concrete; the other arguments reach the native as they are (a symbolic value is
  stored, not decided), and the result is never cached or lifted (mutable state).
- `IMPURE`: natives with a side effect, so a branch calling one is never merged.

`MULTIPLE_VALUES` gives every value of the natives that return several (`floor`,
`gethash`, ...); `NATIVES` has their primary value.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from fractions import Fraction
from typing import Any

from seecer.cpl.builtins import BUILTINS
from seecer.cpl.forms import Keyword, Symbol
from seecer.cpl.lispobjects import (
    HashTable,
    LispVector,
    aref,
    as_int,
    as_number,
    as_sequence,
    as_string,
    as_table,
    clrhash,
    condition_message,
    copy_instance,
    equalp,
    error_object,
    exact,
    gethash_values,
    hash_entries,
    is_function,
    is_number,
    make_array,
    make_condition,
    make_hash_table,
    make_string_stream,
    puthash,
    remhash,
    set_aref,
    set_slot_value,
    slot_boundp,
    slot_value,
    stream_contents,
    stream_write,
    string_stream_p,
    struct_ref,
    typep,
)
from seecer.cpl.natives import NATIVES, NativeError, as_list, eql, lisp_list, truth, truthy
from seecer.cpl.values import (
    lisp_text,
)

# ---------------------------------------------------------------- lambda-list helpers


def _check_keys(fname: Any, args: Any, allowed: Any, allow_other: Any) -> None:
    """`&key` arguments: an even number, each key a symbol, none unknown."""
    items = as_list(args)
    if len(items) % 2:
        raise NativeError(f"{fname}: odd number of keyword arguments")
    keys = items[::2]
    for k in keys:
        if not isinstance(k, Keyword | Symbol):
            raise NativeError(f"{fname}: {lisp_text(k)} is not a keyword argument name")
    if truthy(allow_other):
        return
    for k, v in zip(keys, items[1::2], strict=True):
        if k == Keyword("ALLOW-OTHER-KEYS"):
            if truthy(v):
                return
            break
    names = set(as_list(allowed)) | {Keyword("ALLOW-OTHER-KEYS")}
    for k in keys:
        if k not in names:
            expected = " ".join(str(n) for n in as_list(allowed)) or "none"
            raise NativeError(f"{fname}: unknown keyword argument {k} (expected {expected})")


def _key_find(args: Any, key: Any) -> Any:
    """The first value given for `key` in a keyword argument list, as (value), or NIL."""
    items = as_list(args)
    for i in range(0, len(items) - 1, 2):
        if items[i] == key:
            return (items[i + 1],)
    return None


def _check_end(fname: Any, rest: Any) -> None:
    if rest is not None:
        raise NativeError(f"{fname}: too many arguments ({lisp_text(rest)} left over)")


def _dcar(fname: Any, value: Any) -> Any:
    """The first element of a list being destructured (an error when there is none)."""
    if not isinstance(value, tuple) or not value:
        raise NativeError(f"{fname}: too few elements to destructure")
    return value[0]


def _dlist(fname: Any, value: Any) -> Any:
    if value is not None and not isinstance(value, tuple):
        raise NativeError(f"{fname}: cannot destructure {lisp_text(value)}, not a list")
    return value


# ---------------------------------------------------------------- lists


def _nthcdr(n: Any, lst: Any) -> Any:
    return lisp_list(as_list(lst)[as_int(n) :])


def _list_star(*xs: Any) -> Any:
    if not xs:
        raise NativeError("LIST* needs at least one argument")
    last = xs[-1]
    if last is not None and not isinstance(last, tuple):
        raise NativeError("dotted lists are not supported (LIST* onto a non-list)")
    return lisp_list((*xs[:-1], *as_list(last)))


def _getf(plist: Any, key: Any, default: Any = None) -> Any:
    items = as_list(plist)
    for i in range(0, len(items) - 1, 2):
        if eql(items[i], key):
            return items[i + 1]
    return default


def _putf(plist: Any, key: Any, value: Any) -> Any:
    """The plist with `key` set to `value` (the first occurrence; else added in front)."""
    items = list(as_list(plist))
    for i in range(0, len(items) - 1, 2):
        if eql(items[i], key):
            items[i + 1] = value
            return lisp_list(items)
    return lisp_list([key, value, *items])


def _set_nth(n: Any, lst: Any, value: Any) -> Any:
    items = list(as_list(lst))
    i = as_int(n)
    if not 0 <= i < len(items):
        raise NativeError(f"(SETF NTH): index {i} outside a list of {len(items)}")
    items[i] = value
    return lisp_list(items)


def _subseq(seq: Any, start: Any, end: Any = None) -> Any:
    items = as_sequence(seq)
    s, e = as_int(start), len(items) if end is None else as_int(end)
    if not 0 <= s <= e <= len(items):
        raise NativeError(f"SUBSEQ: bounds {s} {e} outside a sequence of {len(items)}")
    part = items[s:e]
    return part if isinstance(items, str) else lisp_list(part)


def _elt(seq: Any, i: Any) -> Any:
    items = as_sequence(seq)
    index = as_int(i)
    if not 0 <= index < len(items):
        raise NativeError(f"ELT: index {index} outside a sequence of {len(items)}")
    return items[index]


def _length(x: Any) -> int:
    if isinstance(x, str):
        return len(x)
    if isinstance(x, LispVector):
        return len(x.items)
    return len(as_list(x))


def _remove_duplicates(lst: Any) -> Any:
    items = as_list(lst)
    # CL keeps the last occurrence of each element
    return lisp_list(x for i, x in enumerate(items) if not any(eql(x, y) for y in items[i + 1 :]))


def _set_op(op: str) -> Callable[[Any, Any], Any]:
    def run(a: Any, b: Any) -> Any:
        xs, ys = as_list(a), as_list(b)
        inside = [x for x in xs if any(eql(x, y) for y in ys)]
        outside = [x for x in xs if not any(eql(x, y) for y in ys)]
        if op == "intersection":
            return lisp_list(inside)
        if op == "difference":
            return lisp_list(outside)
        extra = [y for y in ys if not any(eql(y, x) for x in xs)]
        return lisp_list([*xs, *extra])

    return run


def _position(x: Any, seq: Any) -> Any:
    for i, item in enumerate(as_sequence(seq)):
        if eql(x, item):
            return i
    return None


def _find(x: Any, seq: Any) -> Any:
    for item in as_sequence(seq):
        if eql(x, item):
            return item
    return None


def _make_list(n: Any, key: Any = None, value: Any = None) -> Any:
    if key is not None and key != Keyword("INITIAL-ELEMENT"):
        raise NativeError("MAKE-LIST takes :INITIAL-ELEMENT")
    return lisp_list([value] * as_int(n))


def _last(lst: Any, n: Any = 1) -> Any:
    items = as_list(lst)
    k = as_int(n)
    return lisp_list(items[len(items) - k :] if k else ())


def _butlast(lst: Any, n: Any = 1) -> Any:
    items = as_list(lst)
    return lisp_list(items[: max(0, len(items) - as_int(n))])


# ---------------------------------------------------------------- numbers


def _division(kind: str) -> Callable[..., tuple]:
    def divide(a: Any, b: Any = 1) -> tuple:
        x, y = Fraction(as_number(a)), Fraction(as_number(b))
        if y == 0:
            raise NativeError("division by zero")
        q = x / y
        if kind == "floor":
            n = math.floor(q)
        elif kind == "ceiling":
            n = math.ceil(q)
        elif kind == "truncate":
            n = math.trunc(q)
        else:  # round: to even on a tie, like CL
            n = round(q)
        r = x - n * y
        return n, (r.numerator if r.denominator == 1 else r)

    return divide


def _expt(base: Any, power: Any) -> Any:
    b, p = as_number(base), as_number(power)
    if isinstance(p, int):
        if b == 0 and p < 0:
            raise NativeError("division by zero")
        out = Fraction(b) ** p
        return out.numerator if out.denominator == 1 else out
    return exact(float(b) ** float(p))


def _sqrt(x: Any) -> Any:
    v = as_number(x)
    if v < 0:
        raise NativeError("SQRT of a negative number is complex (not supported)")
    if isinstance(v, int):
        r = math.isqrt(v)
        if r * r == v:
            return r
    return exact(math.sqrt(v))


def _float_fn(fn: Callable[..., float]) -> Callable[..., Any]:
    return lambda *xs: exact(fn(*(float(as_number(x)) for x in xs)))


def _rem(a: Any, b: Any) -> Any:
    return _division("truncate")(a, b)[1]


# ---------------------------------------------------------------- strings and symbols


def _concatenate(result_type: Any, *parts: Any) -> Any:
    name = result_type.name if isinstance(result_type, Symbol | Keyword) else None
    if name == "STRING":
        return "".join(_string_part(p) for p in parts)
    if name == "LIST":
        return lisp_list(x for p in parts for x in as_sequence(p))
    raise NativeError(f"CONCATENATE into {lisp_text(result_type)} is not supported")


def _coerce(value: Any, result_type: Any) -> Any:
    name = result_type.name if isinstance(result_type, Symbol | Keyword) else None
    if name == "LIST":
        return lisp_list(as_sequence(value))
    if name in ("VECTOR", "SIMPLE-VECTOR", "ARRAY"):
        return LispVector(list(as_sequence(value)))
    if name == "STRING" and isinstance(value, str):
        return value
    if name in ("FLOAT", "SINGLE-FLOAT", "DOUBLE-FLOAT", "NUMBER", "REAL"):
        return as_number(value)
    raise NativeError(f"COERCE to {lisp_text(result_type)} is not supported")


def _string_part(p: Any) -> str:
    if isinstance(p, str):
        return p
    if p is None:
        return ""
    raise NativeError(f"CONCATENATE: {lisp_text(p)} is not a string")


def _write_to_string(x: Any, *options: Any) -> str:
    opts = dict(zip(options[::2], options[1::2], strict=False))
    return lisp_text(x, escape=truthy(opts.get(Keyword("ESCAPE"), True)))


def _search(needle: Any, haystack: Any) -> Any:
    """The first position of `needle` in `haystack` (strings or lists), or NIL."""
    if isinstance(needle, str) and isinstance(haystack, str):
        i = haystack.find(needle)
        return None if i < 0 else i
    small, big = as_sequence(needle), as_sequence(haystack)
    for i in range(len(big) - len(small) + 1):
        if all(eql(a, b) for a, b in zip(small, big[i : i + len(small)], strict=True)):
            return i
    return None


def _parse_integer(text: Any) -> Any:
    try:
        return int(as_string(text).strip())
    except ValueError as exc:
        raise NativeError(f"PARSE-INTEGER: {lisp_text(text)} is not an integer") from exc


_GENSYM = [0]


def _gensym(prefix: Any = "G") -> Symbol:
    _GENSYM[0] += 1
    return Symbol(f"#:{as_string(prefix)}{_GENSYM[0]}")


def _intern(name: Any, package: Any = None) -> Any:
    text = as_string(name)
    if isinstance(package, Keyword | Symbol | str) and as_string(package) == "KEYWORD":
        return Keyword(text)
    return Symbol(text)


def _string_compare(test: Callable[[str, str], bool], fold: bool = False) -> Callable[..., Any]:
    def compare(a: Any, b: Any) -> Any:
        x, y = as_string(a), as_string(b)
        if fold:
            x, y = x.lower(), y.lower()
        return truth(test(x, y))

    return compare


ANY = None

#: name -> (implementation, minimum, maximum arguments); `%` names are internal
_TABLE: dict[str, tuple[Callable[..., Any], int, int | None]] = {
    "%CHECK-KEYS": (_check_keys, 4, 4),
    "%KEY-FIND": (_key_find, 2, 2),
    "%CHECK-END": (_check_end, 2, 2),
    "%DCAR": (_dcar, 2, 2),
    "%DLIST": (_dlist, 2, 2),
    "%PUTF": (_putf, 3, 3),
    "%SET-NTH": (_set_nth, 3, 3),
    "%PUTHASH": (puthash, 3, 3),
    "%SET-AREF": (set_aref, 3, 3),
    "%SET-SLOT-VALUE": (set_slot_value, 3, 3),
    "%STRUCT-REF": (struct_ref, 3, 3),
    "%HASH-ENTRIES": (hash_entries, 1, 1),
    "%ERROR-OBJECT": (error_object, 1, ANY),
    "%CONDITION-OBJECT": (error_object, 1, ANY),
    "%MAKE-STRING-STREAM": (make_string_stream, 0, 0),
    "%STREAM-WRITE": (stream_write, 2, 2),
    "%STREAM-CONTENTS": (stream_contents, 1, 1),
    "%STRING-STREAM-P": (string_stream_p, 1, 1),
    "%COPY-INSTANCE": (copy_instance, 1, 1),
    # lists
    "CADR": (lambda x: NATIVES["SECOND"](x), 1, 1),
    "CDDR": (lambda x: lisp_list(as_list(x)[2:]), 1, 1),
    "CAAR": (lambda x: NATIVES["CAR"](NATIVES["CAR"](x)), 1, 1),
    "CDAR": (lambda x: NATIVES["CDR"](NATIVES["CAR"](x)), 1, 1),
    "CADDR": (lambda x: NATIVES["THIRD"](x), 1, 1),
    "CDDDR": (lambda x: lisp_list(as_list(x)[3:]), 1, 1),
    "CADAR": (lambda x: NATIVES["SECOND"](NATIVES["CAR"](x)), 1, 1),
    "FOURTH": (lambda x: NATIVES["NTH"](3, x), 1, 1),
    "FIFTH": (lambda x: NATIVES["NTH"](4, x), 1, 1),
    "NTHCDR": (_nthcdr, 2, 2),
    "LIST*": (_list_star, 1, ANY),
    "COPY-LIST": (lambda x: lisp_list(as_list(x)), 1, 1),
    "COPY-TREE": (lambda x: x, 1, 1),
    "LAST": (_last, 1, 2),
    "BUTLAST": (_butlast, 1, 2),
    "NCONC": (lambda *xs: NATIVES["APPEND"](*xs), 0, ANY),
    "NREVERSE": (lambda x: NATIVES["REVERSE"](x), 1, 1),
    "REVAPPEND": (lambda a, b: lisp_list((*reversed(as_list(a)), *as_list(b))), 2, 2),
    "SUBSEQ": (_subseq, 2, 3),
    "ELT": (_elt, 2, 2),
    "LENGTH": (_length, 1, 1),
    "GETF": (_getf, 2, 3),
    "REMOVE-DUPLICATES": (_remove_duplicates, 1, 1),
    "UNION": (_set_op("union"), 2, 2),
    "INTERSECTION": (_set_op("intersection"), 2, 2),
    "SET-DIFFERENCE": (_set_op("difference"), 2, 2),
    "ADJOIN": (lambda x, lst: lst if NATIVES["MEMBER"](x, lst) else (x, *as_list(lst)), 2, 2),
    "FIND": (_find, 2, 2),
    "POSITION": (_position, 2, 2),
    "COUNT": (lambda x, s: sum(1 for i in as_sequence(s) if eql(x, i)), 2, 2),
    "MAKE-LIST": (_make_list, 1, 3),
    "LIST-LENGTH": (lambda x: len(as_list(x)), 1, 1),
    "ATOM": (lambda x: truth(not (isinstance(x, tuple) and x)), 1, 1),
    "TREE-EQUAL": (lambda a, b: truth(eql(a, b)), 2, 2),
    # numbers
    "INTEGERP": (lambda x: truth(isinstance(x, int) and not isinstance(x, bool)), 1, 1),
    "FLOATP": (lambda x: truth(isinstance(x, Fraction)), 1, 1),
    "RATIONALP": (lambda x: truth(is_number(x)), 1, 1),
    "REALP": (lambda x: truth(is_number(x)), 1, 1),
    "EVENP": (lambda x: truth(as_int(x) % 2 == 0), 1, 1),
    "ODDP": (lambda x: truth(as_int(x) % 2 == 1), 1, 1),
    "FLOOR": (lambda *a: _division("floor")(*a)[0], 1, 2),
    "CEILING": (lambda *a: _division("ceiling")(*a)[0], 1, 2),
    "TRUNCATE": (lambda *a: _division("truncate")(*a)[0], 1, 2),
    "ROUND": (lambda *a: _division("round")(*a)[0], 1, 2),
    "REM": (_rem, 2, 2),
    "EXPT": (_expt, 2, 2),
    "SQRT": (_sqrt, 1, 1),
    "ISQRT": (lambda x: math.isqrt(as_int(x)), 1, 1),
    "GCD": (lambda *xs: math.gcd(*(as_int(x) for x in xs)), 0, ANY),
    "LCM": (lambda *xs: math.lcm(*(as_int(x) for x in xs)), 0, ANY),
    "SIGNUM": (lambda x: (as_number(x) > 0) - (as_number(x) < 0), 1, 1),
    "FLOAT": (lambda x, proto=None: as_number(x), 1, 2),
    "SIN": (_float_fn(math.sin), 1, 1),
    "COS": (_float_fn(math.cos), 1, 1),
    "TAN": (_float_fn(math.tan), 1, 1),
    "ATAN": (_float_fn(math.atan2), 1, 2),
    "ACOS": (_float_fn(math.acos), 1, 1),
    "ASIN": (_float_fn(math.asin), 1, 1),
    "EXP": (_float_fn(math.exp), 1, 1),
    "LOG": (_float_fn(math.log), 1, 2),
    # strings and symbols
    "STRING": (as_string, 1, 1),
    "SYMBOL-NAME": (as_string, 1, 1),
    "STRING-UPCASE": (lambda s: as_string(s).upper(), 1, 1),
    "STRING-DOWNCASE": (lambda s: as_string(s).lower(), 1, 1),
    "STRING=": (_string_compare(lambda a, b: a == b), 2, 2),
    "STRING-EQUAL": (_string_compare(lambda a, b: a == b, fold=True), 2, 2),
    "STRING<": (_string_compare(lambda a, b: a < b), 2, 2),
    "STRING>": (_string_compare(lambda a, b: a > b), 2, 2),
    "CONCATENATE": (_concatenate, 1, ANY),
    "COERCE": (_coerce, 2, 2),
    "PARSE-INTEGER": (_parse_integer, 1, 1),
    "PRINC-TO-STRING": (lambda x: lisp_text(x, escape=False), 1, 1),
    "PRIN1-TO-STRING": (lambda x: lisp_text(x), 1, 1),
    "WRITE-TO-STRING": (_write_to_string, 1, ANY),
    "SEARCH": (_search, 2, 2),
    "SLEEP": (lambda seconds: None, 1, 1),
    "GENSYM": (_gensym, 0, 1),
    "INTERN": (_intern, 1, 2),
    "MAKE-KEYWORD": (lambda s: Keyword(as_string(s).upper()), 1, 1),
    "EQUALP": (lambda a, b: truth(equalp(a, b)), 2, 2),
    # hash tables and arrays
    "MAKE-HASH-TABLE": (make_hash_table, 0, ANY),
    "GETHASH": (lambda *a: gethash_values(*a)[0], 2, 3),
    "REMHASH": (remhash, 2, 2),
    "CLRHASH": (clrhash, 1, 1),
    "HASH-TABLE-COUNT": (lambda t: len(as_table(t).items), 1, 1),
    "HASH-TABLE-P": (lambda t: truth(isinstance(t, HashTable)), 1, 1),
    "MAKE-ARRAY": (make_array, 1, ANY),
    "VECTOR": (lambda *xs: LispVector(list(xs)), 0, ANY),
    "AREF": (aref, 2, 2),
    "SVREF": (aref, 2, 2),
    # objects, types, conditions
    "SLOT-VALUE": (slot_value, 2, 2),
    "SLOT-BOUNDP": (slot_boundp, 2, 2),
    "TYPEP": (lambda x, spec: truth(typep(x, spec)), 2, 2),
    "FUNCTIONP": (lambda x: truth(is_function(x)), 1, 1),
    "MAKE-CONDITION": (make_condition, 1, ANY),
    "CONDITION-MESSAGE": (condition_message, 1, 1),
}

#: natives returning several values: name -> all values
MULTIPLE_VALUES: dict[str, Callable[..., tuple]] = {
    "FLOOR": _division("floor"),
    "CEILING": _division("ceiling"),
    "TRUNCATE": _division("truncate"),
    "ROUND": _division("round"),
    "GETHASH": gethash_values,
}

#: name -> argument positions the symbolic interpreter makes concrete (see the docstring)
PASS_THROUGH: dict[str, frozenset[int]] = {
    "%CHECK-KEYS": frozenset(),
    "%KEY-FIND": frozenset({1}),
    "%CHECK-END": frozenset(),
    "%DCAR": frozenset(),
    "%DLIST": frozenset(),
    "%PUTF": frozenset({1}),
    "%SET-NTH": frozenset({0}),
    "GETF": frozenset({1}),
    "%PUTHASH": frozenset({0, 1}),
    "GETHASH": frozenset({0, 1}),
    "REMHASH": frozenset({0, 1}),
    "CLRHASH": frozenset({0}),
    "HASH-TABLE-COUNT": frozenset({0}),
    "%HASH-ENTRIES": frozenset({0}),
    "MAKE-HASH-TABLE": frozenset(),
    "AREF": frozenset({0, 1}),
    "SVREF": frozenset({0, 1}),
    "%SET-AREF": frozenset({0, 1}),
    "MAKE-ARRAY": frozenset({0}),
    "VECTOR": frozenset(),
    "SLOT-VALUE": frozenset({0, 1}),
    "SLOT-BOUNDP": frozenset({0, 1}),
    "%SET-SLOT-VALUE": frozenset({0, 1}),
    "%STRUCT-REF": frozenset({0, 1}),
    "%COPY-INSTANCE": frozenset({0}),
    "%STREAM-WRITE": frozenset({0, 1}),
    "%STREAM-CONTENTS": frozenset({0}),
    "%MAKE-STRING-STREAM": frozenset(),
    "GENSYM": frozenset({0}),
    "%CONDITION-OBJECT": frozenset({0}),
}

#: natives with side effects (a branch calling one is not merged)
IMPURE = frozenset(
    {
        "%PUTHASH",
        "REMHASH",
        "CLRHASH",
        "%SET-AREF",
        "%SET-SLOT-VALUE",
        "%STREAM-WRITE",
        "%STREAM-CONTENTS",
        "GENSYM",
        # fluents: a cell is changed; reading a fluent network calls its function
        "%SETF-VALUE",
        "VALUE",
        "WAIT-FOR",
        "%WAIT-FOREVER",
    }
)


def register(
    name: str,
    fn: Callable[..., Any],
    low: int,
    high: int | None,
    keep: frozenset[int] | None = None,
) -> None:
    """Add a native (and its arity); `keep`: its `PASS_THROUGH` positions, if any."""
    NATIVES[name] = fn
    BUILTINS[name] = (low, high)
    if keep is not None:
        PASS_THROUGH[name] = keep


for _name, (_fn, _low, _high) in _TABLE.items():
    register(_name, _fn, _low, _high)
