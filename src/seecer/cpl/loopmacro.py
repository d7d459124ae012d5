"""The `loop` macro lowered to one core `Loop` node.

Supported clauses, in this order: iteration clauses (`for`/`as` with `in`, `on`,
`from/upfrom/downfrom ... to/upto/below/downto/above ... by`, `= ... [then ...]`;
`with`; `repeat`), then main clauses (`do`, `collect`, `append`, `sum`, `count`,
`while`, `until`, `when`/`if`/`unless` + one clause, `return`, `initially`, `finally`).
Leading `while`/`until` become part of the loop test; later ones leave through an inner
block.  A bare `(loop form...)` loops forever (until `return`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from seecer.cpl import core as c
from seecer.cpl.context import ExpansionContext
from seecer.cpl.forms import Form, Keyword, SList, Symbol, show
from seecer.cpl.lowering import and_, error, let, seq, symbol
from seecer.cpl.scope import Scope
from seecer.errors import Span

ITERATION = {"FOR", "AS", "WITH", "REPEAT"}
ACCUMULATE = {
    "COLLECT": "collect",
    "COLLECTING": "collect",
    "APPEND": "append",
    "APPENDING": "append",
    "SUM": "sum",
    "SUMMING": "sum",
    "COUNT": "count",
    "COUNTING": "count",
}
MAIN = {
    "DO",
    "DOING",
    "WHILE",
    "UNTIL",
    "WHEN",
    "IF",
    "UNLESS",
    "RETURN",
    "INITIALLY",
    "FINALLY",
    "THEREIS",
    "ALWAYS",
    "NEVER",
} | set(ACCUMULATE)
RANGE_WORDS = {"FROM", "UPFROM", "DOWNFROM", "TO", "UPTO", "BELOW", "DOWNTO", "ABOVE", "BY"}


def _word(form: Form) -> str | None:
    """The loop keyword spelled by `form` (symbol or keyword), if any."""
    return form.name if isinstance(form, Symbol | Keyword) else None


@dataclass
class _LoopState:
    """What the clauses parsed so far contribute."""

    scope: Scope
    bindings: list[tuple[str, c.Expr]] = field(default_factory=list)
    tests: list[c.Expr] = field(default_factory=list)
    steps: list[c.Expr] = field(default_factory=list)
    body: list[c.Expr] = field(default_factory=list)
    prologue: list[c.Expr] = field(default_factory=list)
    epilogue: list[c.Expr] = field(default_factory=list)
    acc: tuple[str, str] | None = None  # (kind, variable)
    end: str | None = None  # inner block for mid-body exits
    main: bool = False  # a main clause was seen
    default: c.Expr | None = None  # the result without accumulation (T after ALWAYS)


def expand_loop(ex: ExpansionContext, form: SList, scope: Scope) -> c.Expr:
    """Lower a `loop` form."""
    sp = form.span
    items = form.items[1:]
    inner = scope.with_block(None)
    name = None
    if len(items) >= 2 and _word(items[0]) == "NAMED":
        name = symbol(items[1], "a loop name").name
        inner = inner.with_block(name)
        items = items[2:]
    if all(isinstance(item, SList) for item in items):
        body = seq([ex.expr(i, inner) for i in items], sp) if items else c.NIL
        loop = c.Block(None, c.Loop(c.Const(True, sp), body, c.NIL, sp), sp)
    else:
        loop = _Parser(ex, form, items, _LoopState(inner)).run()
    return loop if name is None else c.Block(name, loop, sp)


def _pattern_parts(pattern: Form, value: c.Expr) -> list[tuple[Symbol, c.Expr]]:
    """The variables of a loop destructuring pattern with the part of `value` each gets
    (NIL in the pattern skips a part)."""
    if isinstance(pattern, Symbol):
        return [] if pattern.name == "NIL" else [(pattern, value)]
    if not isinstance(pattern, SList):
        raise error(f"LOOP: cannot destructure into {show(pattern)}", pattern)
    out: list[tuple[Symbol, c.Expr]] = []
    for i, part in enumerate(pattern.items):
        nth = c.Call("NTH", (c.Const(i, pattern.span), value), pattern.span)
        out.extend(_pattern_parts(part, nth))
    return out


class _Parser:
    """Walks the clause list of one extended loop."""

    def __init__(self, ex: ExpansionContext, form: SList, items: tuple[Form, ...], st: _LoopState):
        self.ex = ex
        self.form = form
        self.items = items
        self.i = 0
        self.st = st

    # -- tokens
    def peek(self) -> Form | None:
        return self.items[self.i] if self.i < len(self.items) else None

    def next(self, what: str) -> Form:
        item = self.peek()
        if item is None:
            raise error(f"LOOP: expected {what} at the end of {show(self.form)}", self.form)
        self.i += 1
        return item

    def word(self) -> str | None:
        item = self.peek()
        return _word(item) if item is not None else None

    def expr(self) -> c.Expr:
        return self.ex.expr(self.next("an expression"), self.st.scope)

    def compounds(self) -> list[c.Expr]:
        """The compound forms after `do` / `finally` up to the next clause keyword."""
        out = []
        while isinstance(self.peek(), SList):
            out.append(self.ex.expr(self.next("a form"), self.st.scope))
        if not out:
            raise error("LOOP: expected at least one compound form", self.peek() or self.form)
        return out

    # -- driver
    def run(self) -> c.Expr:
        st, sp = self.st, self.form.span
        while self.peek() is not None:
            item = self.next("a clause")
            word = _word(item)
            if word in ITERATION:
                if st.main:
                    raise error(f"LOOP: {word} after a main clause is not supported", item)
                self.iteration(word, item)
            elif word in MAIN:
                st.main = True
                clause = self.main_clause(word, item, top=True)
                if clause is not None:
                    st.body.append(clause)
            else:
                raise error(f"LOOP: unsupported clause {show(item)}", item)
        loop: c.Expr = c.Loop(
            and_(st.tests, sp),
            seq(st.body, sp) if st.body else c.NIL,
            seq(st.steps, sp) if st.steps else c.NIL,
            sp,
        )
        if st.end is not None:
            loop = c.Block(st.end, loop, sp)
        result: c.Expr = st.default or c.NIL
        if st.acc is not None:
            kind, var = st.acc
            ref = c.VarRef(var, sp)
            result = c.Call("REVERSE", (ref,), sp) if kind in ("collect", "append") else ref
        body = seq([*st.prologue, loop, *st.epilogue, result], sp)
        return c.Block(None, let(st.bindings, body, sp), sp)

    # -- iteration clauses
    def bind(self, var_form: Form, init: c.Expr) -> str:
        name, self.st.scope = self.ex.bind(self.st.scope, symbol(var_form, "a loop variable"))
        self.st.bindings.append((name, init))
        return name

    def guarded(self, expr: c.Expr) -> c.Expr:
        """`expr` only while the earlier termination tests hold (CL evaluates no further)."""
        if not self.st.tests:
            return expr
        return c.If(and_(self.st.tests, expr.span), expr, c.NIL, expr.span)

    def iteration(self, word: str, item: Form) -> None:
        st, sp = self.st, item.span
        if word == "REPEAT":
            count = self.expr()
            tmp = self.ex.fresh("REPEAT")
            st.bindings.append((tmp, count))
            ref = c.VarRef(tmp, sp)
            st.tests.append(c.Call(">", (ref, c.Const(0, sp)), sp))
            st.steps.append(c.SetVar(tmp, c.Call("1-", (ref,), sp), sp))
            return
        var_form = self.next("a variable")
        if isinstance(var_form, SList):
            if word in ("FOR", "AS") and self.word() == "IN":
                self.i += 1
                self.for_in_destructuring(var_form, sp)
                return
            raise error("LOOP: destructuring is only supported in FOR (...) IN", var_form)
        if word == "WITH":
            init = c.NIL
            if self.word() == "=":
                self.i += 1
                init = self.expr()
            self.bind(var_form, init)
            return
        how = self.word()
        if how in ("IN", "ACROSS"):
            self.i += 1
            self.for_in(var_form, sp, across=how == "ACROSS")
        elif how == "ON":
            self.i += 1
            lst = self.expr()
            name = self.bind(var_form, lst)
            ref = c.VarRef(name, sp)
            st.tests.append(c.Call("CONSP", (ref,), sp))
            st.steps.append(c.SetVar(name, c.Call("CDR", (ref,), sp), sp))
        elif how == "=":
            self.i += 1
            first = self.expr()
            tests_before = list(st.tests)
            name = self.bind(var_form, self.guarded(first))
            then = first
            if self.word() == "THEN":
                self.i += 1
                then = self.expr()
            step = c.SetVar(name, then, sp)
            st.steps.append(
                step if not tests_before else c.If(and_(tests_before, sp), step, c.NIL, sp)
            )
        elif how in RANGE_WORDS:
            self.for_range(var_form, sp)
        else:
            raise error(f"LOOP: unsupported FOR clause after {show(var_form)}", var_form)

    def for_in(self, var_form: Form, sp: Span, across: bool = False) -> None:
        st = self.st
        lst = self.expr()
        if across:  # a vector or string: its elements as a list
            lst = c.Call("COERCE", (lst, c.Const(Symbol("LIST"), sp)), sp)
        if self.word() == "BY":
            raise error("LOOP: FOR ... IN ... BY is not supported", self.peek() or self.form)
        tmp = self.ex.fresh("LIST")
        st.bindings.append((tmp, lst))
        ref = c.VarRef(tmp, sp)
        name = self.bind(var_form, c.Call("CAR", (ref,), sp))
        st.tests.append(ref)
        st.steps.append(c.SetVar(tmp, c.Call("CDR", (ref,), sp), sp))
        st.steps.append(c.SetVar(name, c.Call("CAR", (ref,), sp), sp))

    def for_in_destructuring(self, pattern: SList, sp: Span) -> None:
        """`for (a (b c)) in list`: each variable is set from its part of the element."""
        st = self.st
        lst = self.expr()
        tmp = self.ex.fresh("LIST")
        st.bindings.append((tmp, lst))
        ref = c.VarRef(tmp, sp)
        elem = self.ex.fresh("ELEMENT")
        st.bindings.append((elem, c.Call("CAR", (ref,), sp)))
        eref = c.VarRef(elem, sp)
        parts = _pattern_parts(pattern, eref)
        names = [self.bind(var, get) for var, get in parts]
        st.tests.append(ref)
        st.steps.append(c.SetVar(tmp, c.Call("CDR", (ref,), sp), sp))
        st.steps.append(c.SetVar(elem, c.Call("CAR", (ref,), sp), sp))
        for name, (_, get) in zip(names, parts, strict=True):
            st.steps.append(c.SetVar(name, get, sp))

    def for_range(self, var_form: Form, sp: Span) -> None:
        st = self.st
        start: c.Expr = c.Const(0, sp)
        end: tuple[str, c.Expr] | None = None
        by: c.Expr = c.Const(1, sp)
        down = False
        while self.word() in RANGE_WORDS:
            word = self.word()
            self.i += 1
            value = self.expr()
            if word in ("FROM", "UPFROM", "DOWNFROM"):
                start, down = value, down or word == "DOWNFROM"
            elif word == "BY":
                by = value
            else:
                assert word is not None
                end = (word, value)
                down = down or word in ("DOWNTO", "ABOVE")
        name = self.bind(var_form, start)
        ref = c.VarRef(name, sp)
        if end is not None:
            word, limit = end
            if not isinstance(limit, c.Const):
                tmp = self.ex.fresh("END")
                st.bindings.append((tmp, limit))
                limit = c.VarRef(tmp, sp)
            op = {"TO": "<=", "UPTO": "<=", "BELOW": "<", "DOWNTO": ">=", "ABOVE": ">"}[word]
            if word == "TO" and down:
                op = ">="
            st.tests.append(c.Call(op, (ref, limit), sp))
        if not isinstance(by, c.Const):
            tmp = self.ex.fresh("BY")
            st.bindings.append((tmp, by))
            by = c.VarRef(tmp, sp)
        st.steps.append(c.SetVar(name, c.Call("-" if down else "+", (ref, by), sp), sp))

    # -- main clauses
    def exit_if(self, test: c.Expr, sp: Span) -> c.Expr:
        """Leave the loop (to the epilogue) when `test` holds."""
        if self.st.end is None:
            self.st.end = self.ex.fresh("LOOP-END")
        return c.If(test, c.ReturnFrom(self.st.end, c.NIL, sp), c.NIL, sp)

    def main_clause(self, word: str, item: Form, top: bool = False) -> c.Expr | None:
        st, sp = self.st, item.span
        if word in ("DO", "DOING"):
            return seq(self.compounds(), sp)
        if word in ("WHILE", "UNTIL"):
            test = self.expr()
            if word == "UNTIL":
                test = c.Call("NOT", (test,), sp)
            if top and not st.body:
                st.tests.append(test)
                return None
            return self.exit_if(c.Call("NOT", (test,), sp), sp)
        if word in ACCUMULATE:
            return self.accumulate(ACCUMULATE[word], item)
        if word in ("WHEN", "IF", "UNLESS"):
            test = self.expr()
            sub = self.next("a clause")
            sub_word = _word(sub)
            if sub_word not in MAIN - {"INITIALLY", "FINALLY"}:
                raise error(f"LOOP: unsupported clause after {word}: {show(sub)}", sub)
            clause = self.main_clause(sub_word, sub) or c.NIL
            if self.word() in ("AND", "ELSE"):
                raise error(
                    "LOOP: AND / ELSE in conditional clauses is not supported", self.peek() or item
                )
            if self.word() == "END":
                self.i += 1
            if word == "UNLESS":
                return c.If(test, c.NIL, clause, sp)
            return c.If(test, clause, c.NIL, sp)
        if word == "RETURN":
            return c.ReturnFrom(None, self.expr(), sp)
        if word == "THEREIS":
            tmp = self.ex.fresh("THEREIS")
            ref = c.VarRef(tmp, sp)
            return c.Let(
                ((tmp, self.expr()),), c.If(ref, c.ReturnFrom(None, ref, sp), c.NIL, sp), sp
            )
        if word in ("ALWAYS", "NEVER"):
            if st.acc is not None:
                raise error(f"LOOP: cannot mix {word} and {st.acc[0]}", item)
            st.default = c.Const(True, sp)
            leave = c.ReturnFrom(None, c.NIL, sp)
            test = self.expr()
            return (
                c.If(test, c.NIL, leave, sp) if word == "ALWAYS" else c.If(test, leave, c.NIL, sp)
            )
        if word == "INITIALLY":
            st.prologue.extend(self.compounds())
            return None
        assert word == "FINALLY"
        st.epilogue.extend(self.compounds())
        return None

    def accumulate(self, kind: str, item: Form) -> c.Expr:
        st, sp = self.st, item.span
        value = self.expr()
        if self.word() == "INTO":
            raise error("LOOP: INTO is not supported", self.peek() or item)
        if st.acc is None:
            var = self.ex.fresh("ACC")
            init = c.Const(0, sp) if kind in ("sum", "count") else c.NIL
            st.bindings.append((var, init))
            st.acc = (kind, var)
        elif st.acc[0] != kind and {st.acc[0], kind} != {"collect", "append"}:
            raise error(f"LOOP: cannot mix {st.acc[0]} and {kind}", item)
        var = st.acc[1]
        ref = c.VarRef(var, sp)
        if kind == "collect":
            return c.SetVar(var, c.Call("CONS", (value, ref), sp), sp)
        if kind == "append":
            rev = c.Call("REVERSE", (value,), sp)
            return c.SetVar(var, c.Call("APPEND", (rev, ref), sp), sp)
        if kind == "sum":
            return c.SetVar(var, c.Call("+", (ref, value), sp), sp)
        return c.If(value, c.SetVar(var, c.Call("1+", (ref,), sp), sp), c.NIL, sp)
