"""Natives on symbolic values without splitting the path: a native is applied to
every combination of a symbolic argument's options (lifted, up to `LIFT_LIMIT`
combinations), a few understand symbolic values directly (`eq`/`eql`/`equal`
against a constant, `member`, `remove`), and a designator holding symbolic values
is the list of concrete designators it stands for (`designator_options`). A mixin
of `SymbolicInterpreter`: it uses the interpreter's cache and settling.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from seecer.cpl.errors import StepLimit
from seecer.cpl.values import DesignatorValue, Pose, Vec3
from seecer.errors import Span
from seecer.symex import merge
from seecer.symex.values import (
    FALSE,
    TRUE,
    Expr,
    Failed,
    SymBool,
    SymChoice,
    conj,
    disj,
    is_symbolic,
    negation,
)

NOT_HANDLED = object()
LIFT_LIMIT = 512

_STRUCTURAL = {
    "LIST",
    "CONS",
    "CAR",
    "CDR",
    "FIRST",
    "SECOND",
    "THIRD",
    "REST",
    "LAST",
    "APPEND",
    "REVERSE",
    "LENGTH",
    "IDENTITY",
    "ENDP",
    "LISTP",
    "CONSP",
}

_EQUALITY = {"EQ", "EQL", "EQUAL"}


def _choice(options: list[tuple[Any, Expr]], origin: str) -> Any:
    """A SymChoice over the options that are not trivially impossible (merged by value)."""
    merged: dict[Any, list[Expr]] = {}
    for value, cond in options:
        if cond is FALSE:
            continue
        merged.setdefault(value, []).append(cond)
    if len(merged) == 1:
        ((value, conds),) = merged.items()
        if disj(conds) is TRUE:
            return value
    return SymChoice("value", tuple((v, disj(c)) for v, c in merged.items()), origin)


class Lifting:
    """The lifting half of `SymbolicInterpreter` (see the module)."""

    def _lift(self, fn: Any, name: str, args: list[Any], span: Span | None) -> Any:
        """Apply a pure native to every combination of its symbolic arguments' values.

        The result is symbolic over the distinct results (each with the disjunction
        of the conditions that produce it), so the path splits only where the plan
        branches on it, not on every value that flows through a computation.
        Falls back to splitting when there are too many combinations, a result is
        not hashable, or some combination fails.
        """
        choices: list[list[tuple[Any, Expr]]] = []
        size = 1
        for a in args:
            if isinstance(a, SymChoice):
                opts = list(a.options)
            elif isinstance(a, SymBool):
                opts = [(True, a.expr), (None, a.negate().expr)]
            elif isinstance(a, tuple) and any(is_symbolic(x) for x in a):
                if name not in _STRUCTURAL:
                    return NOT_HANDLED
                opts = [(a, TRUE)]  # a list function only moves the elements around
            else:
                opts = [(a, TRUE)]
            size *= len(opts)
            if size > LIFT_LIMIT:
                return NOT_HANDLED
            choices.append(opts)
        groups: dict[Any, list[Expr]] = {}
        import itertools

        for combo in itertools.product(*choices):
            values = [v for v, _ in combo]
            expr = conj(c for _, c in combo)
            failed = next((v for v in values if isinstance(v, Failed)), None)
            if failed is not None:
                groups.setdefault(failed, []).append(expr)
                continue
            if name not in _STRUCTURAL and any(
                isinstance(v, tuple) and self._shapes.of(v)[0] for v in values
            ):
                # A list holding symbolic values: only the symbolic-aware natives apply.
                result = self._symbolic_native(name, values)
                if result is NOT_HANDLED:
                    return NOT_HANDLED
            else:
                try:
                    result = self._call_native(fn, name, values, span)
                    hash(result)
                except TypeError:
                    return NOT_HANDLED  # an unhashable result: split instead
                except StepLimit:
                    raise
                except Exception as exc:  # noqa: BLE001 - kept as a possible outcome
                    result = Failed(exc, tuple(values))
            if isinstance(result, SymChoice):
                for v, cond in result.options:
                    groups.setdefault(v, []).append(conj((expr, cond)))
            elif isinstance(result, SymBool):
                groups.setdefault(True, []).append(conj((expr, result.expr)))
                groups.setdefault(None, []).append(conj((expr, result.negate().expr)))
            else:
                groups.setdefault(result, []).append(expr)
            if len(groups) > LIFT_LIMIT:
                return NOT_HANDLED
        origin = f"({name.lower()} ...)"
        if len(groups) == 1:
            return next(iter(groups))
        options = []
        for result, exprs in groups.items():
            options.append((result, disj(exprs)))
        if all(r is None or r is True or r is False for r, _ in options) and not any(
            isinstance(r, Failed) for r, _ in options
        ):
            truthy = [c for r, c in options if r is not None and r is not False]
            return SymBool(disj(truthy), origin)
        return SymChoice("value", tuple(options), origin)

    def _symbolic_native(self, name: str, args: Sequence[Any]) -> Any:
        if name in ("NOT", "NULL") and len(args) == 1:
            a = args[0]
            if isinstance(a, SymBool):
                return a.negate()
            if isinstance(a, SymChoice):
                nil = [c for v, c in a.options if v is None or v is False]
                if not nil:
                    return None
                if any(isinstance(v, Failed) for v, _ in a.options):
                    return NOT_HANDLED
                return SymBool(disj(nil), a.origin)
        if name in _EQUALITY and len(args) == 2:
            a, b = args
            if isinstance(b, SymChoice) and not is_symbolic(a):
                a, b = b, a
            if isinstance(a, SymChoice) and not is_symbolic(b):
                return a.condition(b)
        if name == "MEMBER" and len(args) == 2 and isinstance(args[1], tuple):
            x, lst = args
            if is_symbolic(x) or any(is_symbolic(e) for e in lst):
                return self._member(x, lst)
        if name == "REMOVE" and len(args) == 2 and isinstance(args[1], tuple):
            x, lst = args
            if (is_symbolic(x) or any(is_symbolic(e) for e in lst)) and len(lst) <= 6:
                return self._remove(x, lst)
        return NOT_HANDLED

    def _equal(self, a: Any, b: Any) -> Expr | None:
        """A SymBool expression for a = b (EQL), or None when it cannot be built."""
        from seecer.cpl.natives import eql

        if isinstance(a, SymBool) or isinstance(b, SymBool):
            return None
        if not is_symbolic(a) and not is_symbolic(b):
            return TRUE if eql(a, b) else FALSE
        if isinstance(b, SymChoice) and not is_symbolic(a):
            a, b = b, a
        if isinstance(a, SymChoice) and not is_symbolic(b):
            return a.condition(b).expr
        if isinstance(a, SymChoice) and isinstance(b, SymChoice):
            parts = []
            for va, ca in a.options:
                for vb, cb in b.options:
                    if isinstance(va, Failed) or isinstance(vb, Failed):
                        return None
                    if eql(va, vb):
                        parts.append(conj((ca, cb)))
            return disj(parts)
        return None

    def _member(self, x: Any, lst: tuple) -> Any:
        """(member x lst) with symbolic values: the tail at the first equal element, or NIL."""
        options = []
        earlier: list[Expr] = []
        for i, e in enumerate(lst):
            eq = self._equal(x, e)
            if eq is None:
                return NOT_HANDLED
            options.append((lst[i:], conj((eq, *[negation(d) for d in earlier]))))
            earlier.append(eq)
        options.append((None, conj(negation(d) for d in earlier)))
        return _choice(options, "(member ...)")

    def _remove(self, x: Any, lst: tuple) -> Any:
        """(remove x lst) with symbolic values: over which elements equal x."""
        import itertools

        eqs = []
        for e in lst:
            eq = self._equal(x, e)
            if eq is None:
                return NOT_HANDLED
            eqs.append(eq)
        options = []
        for removed in itertools.product((False, True), repeat=len(lst)):
            kept = tuple(e for e, r in zip(lst, removed, strict=True) if not r)
            cond = conj(eq if r else negation(eq) for eq, r in zip(eqs, removed, strict=True))
            options.append((kept or None, cond))
        return _choice(options, "(remove ...)")


PERFORM_LIMIT = 64  # concrete designators one symbolic perform may stand for


def leaves(value: Any) -> list:
    """The symbolic values (and failures) inside a value, each once, in order."""
    out: list = []

    def walk(v: Any) -> None:
        if is_symbolic(v) or isinstance(v, Failed):
            if v not in out:
                out.append(v)
        elif isinstance(v, tuple):
            for x in v:
                walk(x)
        elif isinstance(v, DesignatorValue):
            for _, x in v.props:
                walk(x)
        elif isinstance(v, Vec3):
            for x in (v.x, v.y, v.z):
                walk(x)
        elif isinstance(v, Pose):
            walk(v.origin)

    walk(value)
    return out


def _substitute(value: Any, chosen: dict) -> Any:
    if is_symbolic(value):
        return chosen[value]
    if isinstance(value, tuple):
        return tuple(_substitute(v, chosen) for v in value)
    if isinstance(value, DesignatorValue):
        return DesignatorValue(
            value.kind, tuple((k, _substitute(v, chosen)) for k, v in value.props)
        )
    if isinstance(value, Vec3):
        return Vec3(*(_substitute(x, chosen) for x in (value.x, value.y, value.z)))
    if isinstance(value, Pose):
        return Pose(_substitute(value.origin, chosen), value.orientation, value.frame, value.stamp)
    return value


def designator_options(desig: Any, found: list) -> list[tuple[Any, Expr]] | None:
    """The concrete designators a symbolic one (with these `leaves`) stands for,
    each with its condition (a `Failed` in place of a designator where a value in it
    is a failure); None when there are too many, or one is not concrete."""
    import itertools

    choices = []
    size = 1
    for leaf in found:
        if isinstance(leaf, Failed):
            return None
        opts = merge.options_of(leaf)
        size *= len(opts)
        if size > PERFORM_LIMIT:
            return None
        choices.append(opts)
    out: list[tuple[Any, Expr]] = []
    for combo in itertools.product(*choices):
        cond = conj(c for _, c in combo)
        if cond is FALSE:
            continue
        failed = next((v for v, _ in combo if isinstance(v, Failed)), None)
        if failed is not None:
            out.append((failed, cond))
            continue
        concrete = _substitute(desig, {leaf: v for leaf, (v, _) in zip(found, combo, strict=True)})
        if not isinstance(concrete, DesignatorValue) or leaves(concrete):
            return None
        out.append((concrete, cond))
    return out or None
