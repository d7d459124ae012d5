"""Which variables the plan decides on later: the merge heuristic.

Merging a branch that assigns gives each written variable a guarded value. That
pays when the variable only flows into performed designators and values (one
path instead of two); it costs when the plan later branches on the variable: the
branch splits anyway, on a harder condition, and every query in between carries
the guarded value. This is the query-count estimate of Kuznetsov et al.
("Efficient state merging in symbolic execution", PLDI 2012) at its simplest,
computed once per program: a variable is *hot* when its value can reach the test
of an `if` or a loop (directly, through assignments and bindings, through
arguments of user functions, or as what a user function returns), and a branch
whose sides write a hot variable is not merged. It never changes a verdict: a
branch that is not merged splits, as without merging.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Iterator

from seecer.cpl import core as c


def hot_names(program: c.Program) -> frozenset[str]:
    """The variable names whose values may reach a branch or loop test."""
    return _Flows(program).hot()


def _children(e: object) -> Iterator[c.Expr]:
    """The sub-expressions of a form (any field holding forms)."""
    if not dataclasses.is_dataclass(e):
        return
    for f in dataclasses.fields(e):
        v = getattr(e, f.name)
        yield from _forms(v)


def _subforms(e: c.Expr) -> Iterator[c.Expr]:
    """`e` and every form inside it (each once per occurrence, parents first)."""
    stack = [e]
    while stack:
        x = stack.pop()
        yield x
        stack.extend(_children(x))


def _forms(v: object) -> Iterator[c.Expr]:
    if isinstance(v, tuple):
        for x in v:
            yield from _forms(x)
    elif dataclasses.is_dataclass(v) and not isinstance(v, type) and not isinstance(v, c.Params):
        if hasattr(v, "span"):
            yield v  # type: ignore[misc]


class _Flows:
    """Name-level data flow of a program (scopes ignored: a name stands for every
    variable so called, which only makes more of them hot)."""

    def __init__(self, program: c.Program) -> None:
        self.program = program
        self.into: dict[str, set[str]] = {}  # destination -> names flowing into it
        self.tested: set[str] = set()
        self._returns: dict[str, frozenset[str]] = {}

    def hot(self) -> frozenset[str]:
        for fn in self.program.functions.values():
            self._walk(fn.body)
            for _, d in fn.params.optional:
                self._walk(d)
        for g in self.program.globals:
            self._walk(g.init)
            self._flow(g.name, g.init)
        hot = set(self.tested)
        todo = list(hot)
        while todo:
            name = todo.pop()
            for src in self.into.get(name, ()):
                if src not in hot:
                    hot.add(src)
                    todo.append(src)
        return frozenset(hot)

    def _walk(self, e: c.Expr) -> None:
        for x in _subforms(e):
            if isinstance(x, (c.If, c.Loop)):
                self.tested |= self._mentions(x.test)
            elif isinstance(x, c.SetVar):
                self._flow(x.name, x.expr)
            elif isinstance(x, c.Let):
                for name, init in x.bindings:
                    self._flow(name, init)
            elif isinstance(x, c.Call) and isinstance(x.fn, str):
                fn = self.program.functions.get(x.fn)
                if fn is not None:
                    params = list(fn.params.required) + [n for n, _ in fn.params.optional]
                    for name, arg in zip(params, x.args, strict=False):
                        self._flow(name, arg)
                    if fn.params.rest is not None:
                        for arg in x.args[len(params) :]:
                            self._flow(fn.params.rest, arg)
            elif isinstance(x, (c.Apply, c.Lambda, c.FunctionRef)):
                self._opaque_calls(x)

    def _opaque_calls(self, x: c.Expr) -> None:
        """A function value called (`funcall`, `mapcar #'f`): its parameters may get
        anything, so every name the form mentions flows into them."""
        names = self._mentions(x)
        for fn in self.program.functions.values():
            for p in (*fn.params.required, *(n for n, _ in fn.params.optional)):
                self.into.setdefault(p, set()).update(names)

    def _flow(self, dst: str, e: c.Expr) -> None:
        self.into.setdefault(dst, set()).update(self._mentions(e))

    def _mentions(self, e: c.Expr) -> frozenset[str]:
        """The names whose values may flow into `e`'s value (or its test)."""
        out: set[str] = set()
        for x in _subforms(e):
            if isinstance(x, c.VarRef):
                out.add(x.name)
            elif isinstance(x, c.Call) and isinstance(x.fn, str):
                out |= self._returned(x.fn)
        return frozenset(out)

    def _returned(self, name: str) -> frozenset[str]:
        """The names a user function's value may come from (its whole body: a
        conservative superset of its tail positions)."""
        known = self._returns.get(name)
        if known is not None:
            return known
        fn = self.program.functions.get(name)
        self._returns[name] = frozenset()  # a recursive call adds nothing new
        if fn is None:
            return frozenset()
        found = self._mentions(fn.body)
        self._returns[name] = found
        return found


def written_names(e: c.Expr, program: c.Program, memo: dict[str, frozenset[str]]) -> set[str]:
    """The variable names `e` may assign (through the user functions it calls too):
    a branch whose sides write a hot one is split without running them."""
    out: set[str] = set()
    for x in _subforms(e):
        if isinstance(x, c.SetVar):
            out.add(x.name)
        elif isinstance(x, c.Call) and isinstance(x.fn, str) and x.fn in program.functions:
            known = memo.get(x.fn)
            if known is None:
                memo[x.fn] = frozenset()  # recursion adds nothing new
                known = memo[x.fn] = frozenset(
                    written_names(program.functions[x.fn].body, program, memo)
                )
            out |= known
    return out
