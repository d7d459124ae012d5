"""Print syntax-tree formulas back in the `.e` language (for messages and reports)."""

from __future__ import annotations

from seecer.dec import syntax as st

_PREC = {"<->": 1, "->": 2, "|": 3, "&": 4}


def show_term(t: st.Term) -> str:
    if isinstance(t, (st.Var, st.Name)):
        return t.name
    if isinstance(t, st.Int):
        return str(t.value)
    if isinstance(t, st.App):
        return f"{t.name}({','.join(show_term(a) for a in t.args)})"
    if isinstance(t, st.Arith):
        return f"({show_term(t.left)}{t.op}{show_term(t.right)})"
    return f"-{show_term(t.operand)}"


def show_formula(f: st.Formula, outer: int = 0) -> str:
    if isinstance(f, st.Atom):
        return f"{f.pred}({','.join(show_term(a) for a in f.args)})" if f.args else f.pred
    if isinstance(f, st.Compare):
        return f"{show_term(f.left)}{f.op}{show_term(f.right)}"
    if isinstance(f, st.Not):
        return "!" + show_formula(f.operand, 5)
    if isinstance(f, st.Binary):
        p = _PREC[f.op]
        text = f"{show_formula(f.left, p)} {f.op} {show_formula(f.right, p)}"
        return f"({text})" if p <= outer else text
    if isinstance(f, st.Quant):
        names = ",".join(v.name for v in f.variables)
        brackets = f"[{names}]" if f.kind == "forall" else f"{{{names}}}"
        text = f"{brackets} {show_formula(f.body, 0)}"
        return f"({text})" if outer else text
    return "true" if f.value else "false"
