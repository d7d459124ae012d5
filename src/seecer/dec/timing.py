"""How a sentence's instances relate to time, which decides how the incremental
`Session` grounds it as the horizon grows: whether it mentions time at all, a
single top-level time variable with constant offsets (a window), constant times
only, or time inside nested quantifiers (ground again at every horizon); and
whether the domain uses time as data (a sort that grows with the horizon)."""

from __future__ import annotations

from seecer.dec import ir
from seecer.dec.domain import Domain


def time_window(f: ir.Formula, dom: Domain) -> tuple[str, int, int] | None:
    """For a sentence with one top-level time variable v whose every time argument
    is `v + c`: (v, min c, max c), so an instance of layer L has v in
    [L - max c, L - min c] (Happens counts one more). None when that does not hold."""
    tvars: list[str] = []
    body = f
    while isinstance(body, ir.FQuant) and body.kind == "forall":
        tvars.extend(n for n, srt in body.variables if srt == "time")
        body = body.body
    if len(tvars) != 1:
        return None
    (name,) = tvars
    offsets: list[int] = []

    def walk(g: ir.Formula) -> bool:
        if isinstance(g, ir.FAtom):
            sorts = dom.symbols[g.pred].arg_sorts
            for a, sort in zip(g.args, sorts, strict=True):
                if sort != "time":
                    continue
                off = ir.time_offset(a, name)
                if off is None:
                    return False
                offsets.append(off + (1 if g.pred == "Happens" else 0))
            return True
        if isinstance(g, ir.FNot):
            return walk(g.operand)
        if isinstance(g, (ir.FAnd, ir.FOr)):
            return all(walk(p) for p in g.parts)
        if isinstance(g, (ir.FImp, ir.FIff)):
            return walk(g.left) and walk(g.right)
        if isinstance(g, ir.FQuant):
            return walk(g.body)
        return True

    if not walk(body) or not offsets:
        return None
    return name, min(offsets), max(offsets)


def time_as_data(dom: Domain) -> bool:
    """Does a constructor or function take a time argument (so sorts grow with time)?"""
    return any(
        sym.kind in ("ctor", "function") and "time" in sym.arg_sorts for sym in dom.symbols.values()
    )


def fixed_time(f: ir.Formula, dom: Domain) -> int | None:
    """For a sentence whose every time argument is a constant (no time variable, no
    `End`): the latest of them, else None. Such a sentence is complete from that
    layer on, e.g. the facts of an initial state."""
    times: list[ir.Term] = []
    for g in ir.subformulas(f):
        if isinstance(g, ir.FQuant) and any(srt == "time" for _, srt in g.variables):
            return None
        if isinstance(g, ir.FAtom):
            if g.pred == "Happens":
                return None  # narrative facts take part in the completion of Happens
            sorts = dom.symbols[g.pred].arg_sorts
            times.extend(a for a, srt in zip(g.args, sorts, strict=False) if srt == "time")
    for t in ir.terms_of(f):
        if isinstance(t, ir.TEnd) or (isinstance(t, ir.TVar) and t.sort == "time"):
            return None
        if isinstance(t, (ir.TCtor, ir.TFunc)):
            sorts = dom.symbols[t.name].arg_sorts
            times.extend(a for a, srt in zip(t.args, sorts, strict=False) if srt == "time")
    values = [t.value for t in times if isinstance(t, ir.TConst) and isinstance(t.value, int)]
    if not times or len(values) != len(times):
        return None
    return max(values)


def mentions_time(f: ir.Formula, dom: Domain) -> bool:
    """Does a formula have any time-sorted argument or quantified time variable?"""
    for g in ir.subformulas(f):
        if isinstance(g, ir.FAtom) and "time" in dom.symbols[g.pred].arg_sorts:
            return True
        if isinstance(g, ir.FQuant) and any(s == "time" for _, s in g.variables):
            return True
    for t in ir.terms_of(f):
        if isinstance(t, ir.TEnd) or (isinstance(t, ir.TVar) and t.sort == "time"):
            return True
        if isinstance(t, (ir.TCtor, ir.TFunc)) and "time" in dom.symbols[t.name].arg_sorts:
            return True
    return False


def horizon_dependent(f: ir.Formula) -> bool:
    """Does a quantifier below the top-level universal prefix range over time, or does
    the formula mention `End`?"""
    _, body = ir.strip_forall(f)
    nested_time = any(
        isinstance(g, ir.FQuant) and any(s == "time" for _, s in g.variables)
        for g in ir.subformulas(body)
    )
    return nested_time or any(isinstance(t, ir.TEnd) for t in ir.terms_of(f))
