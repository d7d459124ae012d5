"""The closures ground formulas are computed with: terms checked against their
sorts, arithmetic as the DEC reasoner does it, comparisons and junctions that
stop at the first deciding part. An argument outside its sort raises the shared
`Out` (`out()`), which drops the instance it occurs in."""

from __future__ import annotations

from collections.abc import Callable

from seecer.dec import ir
from seecer.dec.cnf import GF, mk_and, mk_or
from seecer.dec.domain import Domain
from seecer.dec.instantiate import Out

Env = dict[str, ir.Value]
TermFn = Callable[[Env], ir.Value]
FormFn = Callable[[Env], GF]

OUT = Out()


def out() -> Out:
    """The shared `Out`, cleared: raised again and again, it would otherwise keep
    every traceback it was raised with (and their frames) alive."""
    OUT.__traceback__ = None
    OUT.__context__ = None
    return OUT


def checked(fn: TermFn, sort: str, dom: Domain) -> TermFn:
    members = dom.domain_set(sort) if not dom.is_integer_sort(sort) else None
    if members is None:
        rng = dom.ranges.get(sort)
        if rng is None:
            return fn
        lo, hi = rng

        def check_int(env: Env) -> ir.Value:
            v = fn(env)
            if not (isinstance(v, int) and lo <= v <= hi):
                raise out()
            return v

        return check_int

    def check(env: Env) -> ir.Value:
        v = fn(env)
        if v not in members:
            raise out()
        return v

    return check


def compile_arith(op: str, left: TermFn, right: TermFn) -> TermFn:
    if op == "+":
        return lambda env: left(env) + right(env)
    if op == "-":
        return lambda env: left(env) - right(env)
    if op == "*":
        return lambda env: left(env) * right(env)
    if op == "/":
        return lambda env: _div(left(env), right(env))
    return lambda env: _mod(left(env), right(env))


def _div(a: int, b: int) -> int:
    if b == 0:
        raise out()
    q = abs(a) // abs(b)
    return q if (a >= 0) == (b >= 0) else -q


def _mod(a: int, b: int) -> int:
    if b == 0:
        raise out()
    return a - b * _div(a, b)


COMPARE = {
    "=": lambda a, b: a == b,
    "!=": lambda a, b: a != b,
    "<": lambda a, b: a < b,
    "<=": lambda a, b: a <= b,
    ">": lambda a, b: a > b,
    ">=": lambda a, b: a >= b,
}


def compile_junction(fns: list[FormFn], conjunctive: bool) -> FormFn:
    if conjunctive:

        def conj(env: Env) -> GF:
            out = []
            for fn in fns:
                v = fn(env)
                if v is False:
                    return False
                if v is not True:
                    out.append(v)
            return mk_and(out)

        return conj

    def disj(env: Env) -> GF:
        out = []
        for fn in fns:
            v = fn(env)
            if v is True:
                return True
            if v is not False:
                out.append(v)
        return mk_or(out)

    return disj
