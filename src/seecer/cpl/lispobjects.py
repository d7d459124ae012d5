"""The run-time data of the Common Lisp CRAM plans use beyond lists and numbers:
classes and instances (CLOS), hash tables, vectors, string streams, conditions,
the type system (`typep`, class precedence), and the conversions natives check
their arguments with. `lispnatives` registers the functions over them."""

from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

from seecer.cpl.forms import Keyword, Symbol
from seecer.cpl.natives import NativeError, as_list, eql, lisp_list, truth
from seecer.cpl.values import (
    CONDITION_PARENTS,
    DesignatorValue,
    Failure,
    Pose,
    Quaternion,
    Vec3,
    condition_isa,
    lisp_text,
)

# ---------------------------------------------------------------- run-time data


@dataclass(eq=False)
class LispClass:
    """A class of `defclass` / `defstruct`: its precedence list (itself first) and slots.

    `slots` maps a slot name to (initarg keyword or None, initform thunk or None)."""

    name: str
    precedence: tuple[str, ...]
    slots: dict[str, tuple[str | None, Any]] = field(default_factory=dict)
    struct: bool = False


@dataclass(eq=False)
class Instance:
    """An object of a `LispClass`: mutable slots (unbound slots are absent)."""

    cls: LispClass
    slots: dict[str, Any]

    def __repr__(self) -> str:
        return f"#<{self.cls.name}>"


class HashTable:
    """`make-hash-table`: keys compared with EQUAL (also for EQL tables)."""

    def __init__(self) -> None:
        self.items: dict[Any, tuple[Any, Any]] = {}

    def __repr__(self) -> str:
        return f"#<HASH-TABLE :COUNT {len(self.items)}>"


class LispVector:
    """`make-array` / `vector`: a mutable one-dimensional array."""

    def __init__(self, items: list[Any]) -> None:
        self.items = items

    def __repr__(self) -> str:
        return "#(" + " ".join(lisp_text(v) for v in self.items) + ")"


class StringStream:
    """The stream of `with-output-to-string`."""

    def __init__(self) -> None:
        self.parts: list[str] = []


def hash_key(value: Any) -> Any:
    """A hash key with EQUAL semantics (T is not 1)."""
    if value is True:
        return ("#T",)
    if isinstance(value, int | Fraction):
        return ("#N", value)
    if isinstance(value, tuple):
        return tuple(hash_key(v) for v in value)
    try:
        hash(value)
    except TypeError as exc:
        raise NativeError(f"cannot use {lisp_text(value)} as a hash key") from exc
    return value


def as_number(value: Any) -> int | Fraction:
    if isinstance(value, bool) or not isinstance(value, int | Fraction):
        raise NativeError(f"not a number: {lisp_text(value)}")
    return value


def as_int(value: Any) -> int:
    if isinstance(value, bool) or not isinstance(value, int):
        raise NativeError(f"not an integer: {lisp_text(value)}")
    return value


def exact(x: float) -> Fraction | int:
    """A float result as the exact value seecer uses for decimals."""
    f = Fraction(repr(x))
    return f.numerator if f.denominator == 1 else f


def as_string(value: Any) -> str:
    if isinstance(value, str):
        return value
    if isinstance(value, Keyword | Symbol):
        return value.name
    if value is None:
        return "NIL"
    if value is True:
        return "T"
    raise NativeError(f"not a string designator: {lisp_text(value)}")


def as_sequence(seq: Any) -> tuple | str:
    if isinstance(seq, str):
        return seq
    if isinstance(seq, LispVector):
        return tuple(seq.items)
    return as_list(seq)


# ---------------------------------------------------------------- objects


def equalp(a: Any, b: Any) -> bool:
    if isinstance(a, str) and isinstance(b, str):
        return a.lower() == b.lower()
    if isinstance(a, tuple) and isinstance(b, tuple):
        return len(a) == len(b) and all(equalp(x, y) for x, y in zip(a, b, strict=True))
    if is_number(a) and is_number(b):
        return a == b
    return eql(a, b)


# ---------------------------------------------------------------- hash tables, vectors


def make_hash_table(*options: Any) -> HashTable:
    return HashTable()


def as_table(t: Any) -> HashTable:
    if not isinstance(t, HashTable):
        raise NativeError(f"not a hash table: {lisp_text(t)}")
    return t


def gethash_values(key: Any, table: Any, default: Any = None) -> tuple:
    entry = as_table(table).items.get(hash_key(key))
    return (default, None) if entry is None else (entry[1], True)


def puthash(key: Any, table: Any, value: Any) -> Any:
    as_table(table).items[hash_key(key)] = (key, value)
    return value


def remhash(key: Any, table: Any) -> Any:
    return truth(as_table(table).items.pop(hash_key(key), None) is not None)


def clrhash(table: Any) -> Any:
    as_table(table).items.clear()
    return table


def hash_entries(table: Any) -> Any:
    return lisp_list((k, v) for k, v in as_table(table).items.values())


def _vector(v: Any) -> LispVector:
    if not isinstance(v, LispVector):
        raise NativeError(f"not an array: {lisp_text(v)}")
    return v


def make_array(size: Any, *options: Any) -> LispVector:
    n = as_int(size[0] if isinstance(size, tuple) and len(size) == 1 else size)
    opts = dict(zip(options[::2], options[1::2], strict=False))
    if Keyword("INITIAL-CONTENTS") in opts:
        items = list(as_sequence(opts[Keyword("INITIAL-CONTENTS")]))
        if len(items) != n:
            raise NativeError("MAKE-ARRAY: :INITIAL-CONTENTS has the wrong length")
        return LispVector(items)
    return LispVector([opts.get(Keyword("INITIAL-ELEMENT"))] * n)


def aref(v: Any, i: Any) -> Any:
    items = _vector(v).items
    index = as_int(i)
    if not 0 <= index < len(items):
        raise NativeError(f"AREF: index {index} outside an array of {len(items)}")
    return items[index]


def set_aref(v: Any, i: Any, value: Any) -> Any:
    aref(v, i)
    _vector(v).items[as_int(i)] = value
    return value


# ---------------------------------------------------------------- instances


def _instance(obj: Any) -> Instance:
    if not isinstance(obj, Instance):
        raise NativeError(f"not an object of a class: {lisp_text(obj)}")
    return obj


def _slot_name(slot: Any) -> str:
    if not isinstance(slot, Symbol):
        raise NativeError(f"slot name must be a symbol: {lisp_text(slot)}")
    return slot.name


def slot_value(obj: Any, slot: Any) -> Any:
    inst, name = _instance(obj), _slot_name(slot)
    if name not in inst.cls.slots:
        raise NativeError(f"{inst.cls.name} has no slot {name}")
    if name not in inst.slots:
        raise NativeError(f"the slot {name} of {inst.cls.name} is unbound")
    return inst.slots[name]


def set_slot_value(obj: Any, slot: Any, value: Any) -> Any:
    inst, name = _instance(obj), _slot_name(slot)
    if name not in inst.cls.slots:
        raise NativeError(f"{inst.cls.name} has no slot {name}")
    inst.slots[name] = value
    return value


def slot_boundp(obj: Any, slot: Any) -> Any:
    return truth(_slot_name(slot) in _instance(obj).slots)


def struct_ref(cls: Any, slot: Any, obj: Any) -> Any:
    """A defstruct accessor: `obj` must be of the struct type (or a sub-struct)."""
    if not isinstance(obj, Instance) or cls.name not in obj.cls.precedence:
        raise NativeError(f"{lisp_text(obj)} is not a {cls.name}")
    return slot_value(obj, slot)


def copy_instance(obj: Any) -> Instance:
    inst = _instance(obj)
    return Instance(inst.cls, dict(inst.slots))


# ---------------------------------------------------------------- types

_NUMBER_TYPES = {"NUMBER", "REAL", "RATIONAL"}


def is_number(x: Any) -> bool:
    return isinstance(x, int | Fraction) and not isinstance(x, bool)


def is_function(x: Any) -> bool:
    from seecer.cpl.interp import Closure, FunctionValue

    return isinstance(x, Closure | FunctionValue)


def class_name_of(x: Any) -> str:
    """The name of the most specific class of a value (for method dispatch)."""
    if isinstance(x, Instance):
        return x.cls.name
    return class_precedence(x)[0]


def class_precedence(x: Any) -> tuple[str, ...]:
    """The class precedence list of a value, most specific first, ending in T."""
    if isinstance(x, Instance):
        return x.cls.precedence
    if x is None:
        return ("NULL", "SYMBOL", "LIST", "SEQUENCE", "T")
    if x is True:
        return ("BOOLEAN", "SYMBOL", "T")
    if isinstance(x, Keyword):
        return ("KEYWORD", "SYMBOL", "T")
    if isinstance(x, Symbol):
        return ("SYMBOL", "T")
    if isinstance(x, int):
        return ("INTEGER", "RATIONAL", "REAL", "NUMBER", "T")
    if isinstance(x, Fraction):
        return ("FLOAT", "REAL", "NUMBER", "T")
    if isinstance(x, str):
        return ("STRING", "VECTOR", "ARRAY", "SEQUENCE", "T")
    if isinstance(x, tuple):
        return ("CONS", "LIST", "SEQUENCE", "T")
    if isinstance(x, LispVector):
        return ("VECTOR", "ARRAY", "SEQUENCE", "T")
    if isinstance(x, HashTable):
        return ("HASH-TABLE", "T")
    if isinstance(x, DesignatorValue):
        return (f"{x.kind.upper()}-DESIGNATOR", "DESIGNATOR", "T")
    if isinstance(x, Failure):
        chain = [x.type]
        while chain[-1] != "CONDITION":
            chain.append(CONDITION_PARENTS.get(chain[-1], "PLAN-FAILURE"))
        return (*chain, "T")
    if isinstance(x, Vec3):
        return ("3D-VECTOR", "T")
    if isinstance(x, Quaternion):
        return ("QUATERNION", "T")
    if isinstance(x, Pose):
        return ("POSE-STAMPED", "POSE", "T") if x.frame is not None else ("POSE", "T")
    if is_function(x):
        return ("FUNCTION", "T")
    return ("T",)


def typep(x: Any, spec: Any) -> bool:
    """`(typep x 'spec)` for class names, the CL type names plans use, and
    `(or ...)`, `(and ...)`, `(not ...)`, `(member ...)`, `(eql x)`, `(integer lo hi)`."""
    if spec is True:
        return True
    if spec is None:
        return False
    if isinstance(spec, tuple) and spec and isinstance(spec[0], Symbol):
        head, args = spec[0].name, spec[1:]
        if head == "OR":
            return any(typep(x, s) for s in args)
        if head == "AND":
            return all(typep(x, s) for s in args)
        if head == "NOT" and len(args) == 1:
            return not typep(x, args[0])
        if head == "MEMBER":
            return any(eql(x, a) for a in args)
        if head == "EQL" and len(args) == 1:
            return eql(x, args[0])
        if head in ("INTEGER", "REAL", "NUMBER", "RATIONAL", "FLOAT"):
            if not typep(x, Symbol(head)):
                return False
            low = args[0] if args else None
            high = args[1] if len(args) > 1 else None
            low_ok = low is None or low == Symbol("*") or x >= low
            return low_ok and (high is None or high == Symbol("*") or x <= high)
        raise NativeError(f"type specifier {lisp_text(spec)} is not supported")
    if not isinstance(spec, Symbol | Keyword):
        raise NativeError(f"not a type specifier: {lisp_text(spec)}")
    name = spec.name
    if name == "ATOM":
        return not (isinstance(x, tuple) and x)
    if name in ("FIXNUM", "BIT", "UNSIGNED-BYTE"):
        return isinstance(x, int) and not isinstance(x, bool) and (name == "FIXNUM" or x >= 0)
    if name in _NUMBER_TYPES:
        return is_number(x)
    if name in ("FLOAT", "SINGLE-FLOAT", "DOUBLE-FLOAT", "RATIO"):
        return isinstance(x, Fraction)
    if name == "SIMPLE-STRING":
        return isinstance(x, str)
    if name == "CONDITION" or name in CONDITION_PARENTS:
        return isinstance(x, Failure) and condition_isa(x.type, name)
    if isinstance(x, Failure):
        return condition_isa(x.type, name)
    return name in class_precedence(x)


# ---------------------------------------------------------------- conditions


def make_condition(ctype: Any, *initargs: Any) -> Failure:
    if not isinstance(ctype, Symbol | Keyword):
        raise NativeError(f"not a condition type: {lisp_text(ctype)}")
    opts = dict(zip(initargs[::2], initargs[1::2], strict=False))
    control = opts.get(Keyword("FORMAT-CONTROL"))
    message = ""
    if isinstance(control, str):
        from seecer.cpl.interp import format_text

        message = format_text(control, as_list(opts.get(Keyword("FORMAT-ARGUMENTS"))))
    return Failure(ctype.name, message, tuple(initargs))


def error_object(datum: Any, *args: Any) -> Failure:
    """The condition `(error datum args...)` signals."""
    if isinstance(datum, Failure):
        return datum
    if isinstance(datum, str):
        from seecer.cpl.interp import format_text

        return Failure("SIMPLE-ERROR", format_text(datum, args), args)
    if isinstance(datum, Symbol | Keyword):
        return make_condition(datum, *args)
    raise NativeError(f"ERROR with {lisp_text(datum)}")


def condition_message(cond: Any) -> Any:
    if not isinstance(cond, Failure):
        raise NativeError(f"not a condition: {lisp_text(cond)}")
    return cond.message


# ---------------------------------------------------------------- streams


def make_string_stream() -> StringStream:
    return StringStream()


def stream_write(stream: Any, text: Any) -> Any:
    if not isinstance(stream, StringStream):
        raise NativeError(f"not a string output stream: {lisp_text(stream)}")
    stream.parts.append(text)
    return None


def stream_contents(stream: Any) -> str:
    if not isinstance(stream, StringStream):
        raise NativeError(f"not a string output stream: {lisp_text(stream)}")
    text = "".join(stream.parts)
    stream.parts.clear()
    return text


def string_stream_p(x: Any) -> Any:
    return truth(isinstance(x, StringStream))


# ---------------------------------------------------------------- registration
