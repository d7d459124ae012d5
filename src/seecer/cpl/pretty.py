"""A compact S-expression rendering of core expressions, for tests and debugging."""

from __future__ import annotations

from seecer.cpl import core as c
from seecer.cpl.forms import Symbol
from seecer.cpl.values import lisp_text


def value_text(value: object) -> str:
    """A value printed the way Lisp would print it (`~s`; decimals as decimals)."""
    return lisp_text(value)


def pretty(e: c.Expr | c.Handler) -> str:
    """Render a core expression on one line."""
    p = pretty
    match e:
        case c.Const(value=v):
            text = value_text(v)
            return f"'{text}" if isinstance(v, Symbol | tuple) else text
        case c.VarRef(name=n):
            return n
        case c.SetVar(name=n, expr=x):
            return f"(set {n} {p(x)})"
        case c.If(test=t, then=a, else_=b):
            return f"(if {p(t)} {p(a)} {p(b)})"
        case c.Seq(exprs=xs):
            return "(seq" + "".join(" " + p(x) for x in xs) + ")"
        case c.Let(bindings=bs, body=b):
            binds = " ".join(f"({n} {p(x)})" for n, x in bs)
            return f"(let ({binds}) {p(b)})"
        case c.Lambda(params=ps, body=b):
            return f"(lambda {_params(ps)} {p(b)})"
        case c.FunctionRef(name=n):
            return f"#'{n}"
        case c.Call(fn=f, args=args):
            head = f if isinstance(f, str) else f"funcall {p(f)}"
            return "(" + head + "".join(" " + p(a) for a in args) + ")"
        case c.Block(name=n, body=b):
            return f"(block {n or 'NIL'} {p(b)})"
        case c.ReturnFrom(name=n, value=v):
            return f"(return-from {n or 'NIL'} {p(v)})"
        case c.Loop(test=t, body=b, step=s):
            return f"(loop {p(t)} {p(b)} {p(s)})"
        case c.Designator(kind=k, props=props):
            return f"(a {k}" + "".join(f" (:{key} {p(v)})" for key, v in props) + ")"
        case c.Perform(designator=d):
            return f"(perform {p(d)})"
        case c.Par() | c.SeqPlan() | c.Pursue() | c.TryInOrder():
            name = {
                c.Par: "par",
                c.SeqPlan: "seq-plan",
                c.Pursue: "pursue",
                c.TryInOrder: "try-in-order",
            }[type(e)]
            return f"({name}" + "".join(" " + p(x) for x in e.children) + ")"
        case c.Monitored(monitors=ms, body=b):
            shown = [
                f"({m.kind} {p(m.fluent)}" + (f" {p(m.body)})" if m.body is not None else ")")
                for m in ms
            ]
            return "(monitored (" + " ".join(shown) + f") {p(b)})"
        case c.Handler(condition=t, var=v, body=b):
            return f"({t} ({v or ''}) {p(b)})"
        case c.WithFailureHandling(clauses=cs, body=b):
            return "(wfh (" + " ".join(p(h) for h in cs) + f") {p(b)})"
        case c.Retry():
            return "(retry)"
        case c.Fail(condition=x, args=args):
            return "(fail " + p(x) + "".join(" " + p(a) for a in args) + ")"
        case c.Print(op=op, args=args, to_string=s):
            dest = " NIL" if op == "format" and s else (" T" if op == "format" else "")
            return f"({op}{dest}" + "".join(" " + p(a) for a in args) + ")"
        case c.Apply(fn=f, args=args):
            return f"(apply {p(f)}" + "".join(" " + p(a) for a in args) + ")"
        case c.Values(expr=x):
            return f"(values-list {p(x)})"
        case c.MultipleValueList(expr=x):
            return f"(multiple-value-list {p(x)})"
        case c.UnwindProtect(body=b, cleanup=x):
            return f"(unwind-protect {p(b)} {p(x)})"
    raise TypeError(f"not a core expression: {e!r}")


def _params(ps: c.Params) -> str:
    parts = list(ps.required)
    if ps.optional:
        parts.append("&optional")
        parts += [f"({n} {pretty(d)})" for n, d in ps.optional]
    if ps.rest:
        parts += ["&rest", ps.rest]
    if ps.signature is not None and ps.signature.keys is not None:
        parts += ["&key", *ps.signature.keys]
    return "(" + " ".join(parts) + ")"
