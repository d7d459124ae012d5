"""Check sentences against the declarations and turn them into typed formulas.

Errors name the exact place: undeclared symbols and sorts, wrong arity, sort
mismatches, free variables, a fluent used as a predicate, and so on.
"""

from __future__ import annotations

from seecer.dec import ir
from seecer.dec import syntax as st
from seecer.dec.domain import Domain, Sentence
from seecer.dec.errors import DecSemanticError

Scope = dict[str, str]


def build_domain(statements: list[st.Statement], files: list[str] | None = None) -> Domain:
    """The checked domain of a loaded program: its declarations, then its sentences."""
    dom, formulas = Domain.declared(statements, files)
    check_sentences(dom, formulas)
    for stmt in formulas:
        dom.warnings.extend(_chain_warnings(stmt.formula))
    return dom


def check_sentences(dom: Domain, formulas: list[st.FormulaStmt]) -> None:
    """Check every sentence; fill dom.sentences, dom.properties, dom.function_tables."""
    for stmt in formulas:
        if _mentions_ignored(stmt.formula, dom.ignore):
            continue
        checker = _Checker(dom, allow_end=stmt.kind == "goal")
        formula = checker.formula(stmt.formula, {})
        sentence = Sentence(formula, stmt.label, stmt.span, stmt.kind, stmt.name, stmt.formula)
        if stmt.kind != "axiom":
            dom.properties.append(sentence)
            continue
        if stmt.label is None and _record_function_value(dom, formula):
            continue
        dom.sentences.append(sentence)


def _mentions_ignored(f: st.Formula, ignored: set[str]) -> bool:
    if not ignored:
        return False
    if isinstance(f, st.Atom):
        return f.pred in ignored or any(_term_mentions(a, ignored) for a in f.args)
    if isinstance(f, st.Compare):
        return _term_mentions(f.left, ignored) or _term_mentions(f.right, ignored)
    if isinstance(f, st.Not):
        return _mentions_ignored(f.operand, ignored)
    if isinstance(f, st.Binary):
        return _mentions_ignored(f.left, ignored) or _mentions_ignored(f.right, ignored)
    if isinstance(f, st.Quant):
        return _mentions_ignored(f.body, ignored)
    return False


def _term_mentions(t: st.Term, ignored: set[str]) -> bool:
    if isinstance(t, st.App):
        return t.name in ignored or any(_term_mentions(a, ignored) for a in t.args)
    if isinstance(t, st.Name):
        return t.name in ignored
    if isinstance(t, st.Arith):
        return _term_mentions(t.left, ignored) or _term_mentions(t.right, ignored)
    if isinstance(t, st.Neg):
        return _term_mentions(t.operand, ignored)
    return False


def _ground_value(t: ir.Term) -> ir.Value | None:
    if isinstance(t, ir.TConst):
        return t.value
    if isinstance(t, ir.TCtor):
        args = [_ground_value(a) for a in t.args]
        if any(a is None for a in args):
            return None
        return (t.name, *args)
    if isinstance(t, ir.TNeg):
        v = _ground_value(t.operand)
        return -v if isinstance(v, int) else None
    return None


def _record_function_value(dom: Domain, f: ir.Formula) -> bool:
    """`F(c1,...)=v.` with ground arguments defines a table entry of function F."""
    if not (isinstance(f, ir.FCmp) and f.op == "="):
        return False
    for fn, other in ((f.left, f.right), (f.right, f.left)):
        if not isinstance(fn, ir.TFunc):
            continue
        args = tuple(_ground_value(a) for a in fn.args)
        value = _ground_value(other)
        if value is None or any(a is None for a in args):
            continue
        table = dom.function_tables.setdefault(fn.name, {})
        old = table.get(args)
        if old is not None and old != value:
            shown = ", ".join(ir.format_value(a) for a in args)
            raise DecSemanticError(
                f"function {fn.name}({shown}) given two values: "
                f"{ir.format_value(old)} and {ir.format_value(value)}",
                f.span,
            )
        table[args] = value
        return True
    return False


END = "End"


class _Checker:
    def __init__(self, dom: Domain, allow_end: bool = False) -> None:
        self.dom = dom
        self.allow_end = allow_end

    # ------------------------------------------------------------ formulas

    def formula(self, f: st.Formula, scope: Scope) -> ir.Formula:
        if isinstance(f, st.Atom):
            return self.atom(f, scope)
        if isinstance(f, st.Compare):
            return self.compare(f, scope)
        if isinstance(f, st.Not):
            return ir.FNot(self.formula(f.operand, scope), f.span)
        if isinstance(f, st.Binary):
            left = self.formula(f.left, scope)
            right = self.formula(f.right, scope)
            if f.op == "&":
                return ir.FAnd(_flat(ir.FAnd, (left, right)), f.span)
            if f.op == "|":
                return ir.FOr(_flat(ir.FOr, (left, right)), f.span)
            if f.op == "->":
                return ir.FImp(left, right, f.span)
            return ir.FIff(left, right, f.span)
        if isinstance(f, st.Quant):
            inner = dict(scope)
            variables = []
            for v in f.variables:
                sort = st.variable_sort(v.name)
                if sort not in self.dom.sorts:
                    raise DecSemanticError(
                        f"variable '{v.name}' has undeclared sort '{sort}'", v.span
                    )
                inner[v.name] = sort
                variables.append((v.name, sort))
            return ir.FQuant(f.kind, tuple(variables), self.formula(f.body, inner), f.span)
        if isinstance(f, st.Const):
            return ir.FBool(f.value, f.span)
        raise DecSemanticError(f"not a formula: {f!r}")  # pragma: no cover

    def atom(self, f: st.Atom, scope: Scope) -> ir.Formula:
        sym = self.dom.symbols.get(f.pred)
        if sym is None:
            if f.pred in self.dom.constants:
                raise DecSemanticError(
                    f"'{f.pred}' is a constant of sort '{self.dom.constants[f.pred]}', "
                    "not a predicate",
                    f.span,
                )
            raise DecSemanticError(f"undeclared predicate '{f.pred}'", f.span)
        if sym.kind != "predicate":
            hint = ""
            if sym.sort == "fluent":
                hint = f"; write HoldsAt({f.pred}(...), time)"
            elif sym.sort == "event":
                hint = f"; write Happens({f.pred}(...), time)"
            raise DecSemanticError(
                f"'{f.pred}' is a {_kind_name(sym)}, not a predicate{hint}", f.span
            )
        args = self.args(f.pred, sym.arg_sorts, f.args, scope, f.span)
        return ir.FAtom(f.pred, args, f.span)

    def compare(self, f: st.Compare, scope: Scope) -> ir.Formula:
        left = self.term(f.left, scope)
        right = self.term(f.right, scope)
        ls, rs = left.sort, right.sort
        if f.op in ("=", "!="):
            if not self._comparable(ls, rs):
                raise DecSemanticError(
                    f"cannot compare a term of sort '{ls}' with one of sort '{rs}'", f.span
                )
        else:
            for t, s in ((f.left, ls), (f.right, rs)):
                if not self.dom.is_integer_sort(s):
                    raise DecSemanticError(
                        f"'{f.op}' needs integer terms, got sort '{s}'", _span(t, f.span)
                    )
        return ir.FCmp(f.op, left, right, f.span)

    def _comparable(self, a: str, b: str) -> bool:
        dom = self.dom
        if dom.is_integer_sort(a) and dom.is_integer_sort(b):
            return True
        return (
            bool(dom.supersorts(a) & dom.supersorts(b))
            or dom.is_subsort(a, b)
            or dom.is_subsort(b, a)
        )

    # ------------------------------------------------------------ terms

    def args(
        self,
        name: str,
        sorts: tuple[str, ...],
        args: tuple[st.Term, ...],
        scope: Scope,
        span: st.Span,
    ) -> tuple[ir.Term, ...]:
        if len(args) != len(sorts):
            raise DecSemanticError(
                f"'{name}' takes {len(sorts)} argument{'s' if len(sorts) != 1 else ''}, "
                f"given {len(args)}",
                span,
            )
        out = []
        for i, (a, sort) in enumerate(zip(args, sorts, strict=True)):
            t = self.term(a, scope)
            if not self._fits(t.sort, sort):
                raise DecSemanticError(
                    f"argument {i + 1} of '{name}' must be of sort '{sort}', "
                    f"got a term of sort '{t.sort}'",
                    _span(a, span),
                )
            out.append(t)
        return tuple(out)

    def _fits(self, actual: str, expected: str) -> bool:
        dom = self.dom
        if dom.is_subsort(actual, expected):
            return True
        if dom.is_integer_sort(actual) and dom.is_integer_sort(expected):
            return True
        # A supersort variable in a subsort position is allowed when the sorts overlap:
        # instances outside the position's sort are dropped while grounding.
        return dom.is_subsort(expected, actual)

    def term(self, t: st.Term, scope: Scope) -> ir.Term:
        dom = self.dom
        if isinstance(t, st.Var):
            sort = scope.get(t.name)
            if sort is None:
                raise DecSemanticError(
                    f"free variable '{t.name}' (quantify it with [{t.name}] or {{{t.name}}})",
                    t.span,
                )
            return ir.TVar(t.name, sort, t.span)
        if isinstance(t, st.Int):
            return ir.TConst(t.value, "integer", t.span)
        if isinstance(t, st.Name):
            if t.name == END and END not in dom.constants and END not in dom.symbols:
                if not self.allow_end:
                    raise DecSemanticError(
                        "'End' (the last timepoint) may only be used in goal properties",
                        t.span,
                    )
                return ir.TEnd("time", t.span)
            if t.name in dom.constants:
                return ir.TConst(t.name, dom.constants[t.name], t.span)
            sym = dom.symbols.get(t.name)
            if sym is None:
                raise DecSemanticError(f"undeclared constant '{t.name}'", t.span)
            return self.application(sym, (), scope, t.span)
        if isinstance(t, st.App):
            sym = dom.symbols.get(t.name)
            if sym is None:
                if t.name in dom.constants:
                    raise DecSemanticError(f"constant '{t.name}' cannot take arguments", t.span)
                raise DecSemanticError(f"undeclared function or fluent '{t.name}'", t.span)
            return self.application(sym, t.args, scope, t.span)
        if isinstance(t, st.Arith):
            left = self.term(t.left, scope)
            right = self.term(t.right, scope)
            for sub, node in ((left, t.left), (right, t.right)):
                if not dom.is_integer_sort(sub.sort):
                    raise DecSemanticError(
                        f"'{t.op}' needs integer terms, got sort '{sub.sort}'",
                        _span(node, t.span),
                    )
            return ir.TArith(t.op, left, right, "integer", t.span)
        if isinstance(t, st.Neg):
            inner = self.term(t.operand, scope)
            if not dom.is_integer_sort(inner.sort):
                raise DecSemanticError(
                    f"'-' needs an integer term, got sort '{inner.sort}'", t.span
                )
            if isinstance(inner, ir.TConst) and isinstance(inner.value, int):
                return ir.TConst(-inner.value, "integer", t.span)
            return ir.TNeg(inner, "integer", t.span)
        raise DecSemanticError(f"not a term: {t!r}")  # pragma: no cover

    def application(self, sym, args: tuple[st.Term, ...], scope: Scope, span: st.Span) -> ir.Term:
        if sym.kind == "predicate":
            raise DecSemanticError(f"predicate '{sym.name}' used as a term", span)
        checked = self.args(sym.name, sym.arg_sorts, args, scope, span)
        if sym.kind == "ctor":
            return ir.TCtor(sym.name, checked, sym.sort, span)
        return ir.TFunc(sym.name, checked, sym.sort, span)


def _flat(cls, parts: tuple[ir.Formula, ...]) -> tuple[ir.Formula, ...]:
    out: list[ir.Formula] = []
    for p in parts:
        if isinstance(p, cls):
            out.extend(p.parts)
        else:
            out.append(p)
    return tuple(out)


def _kind_name(sym) -> str:
    if sym.kind == "function":
        return "function"
    return sym.sort if sym.sort in ("fluent", "event") else f"constructor of sort '{sym.sort}'"


def _span(node, default: st.Span) -> st.Span:
    span = getattr(node, "span", None)
    return span if span is not None and span.line else default


def _chain_warnings(f: st.Formula) -> list[str]:
    """A warning for each unparenthesised chain of `->`/`<->` in a formula.

    The DEC reasoner's grammar reads `A -> B -> C` as `(A -> B) -> C` (one
    precedence level, left-associative), which surprises readers who expect the
    right-associative reading of logic textbooks.
    """
    out: list[str] = []
    stack: list[object] = [f]
    while stack:
        g = stack.pop()
        if isinstance(g, st.Binary):
            if g.chain:
                out.append(
                    f"{g.span}: warning: `{g.left.op} ... {g.op}` chain read left to right, "
                    f"as `(... {g.left.op} ...) {g.op} ...` (the DEC reasoner's grammar); "
                    "add parentheses to say which you mean"
                )
            stack.extend((g.left, g.right))
        elif isinstance(g, st.Not):
            stack.append(g.operand)
        elif isinstance(g, st.Quant):
            stack.append(g.body)
    return out
