"""`mutex` and `xor` as the sentences the DEC reasoner generates for them.

`mutex A, B, ...` (at most one) becomes, for every ordered pair of distinct
symbols, `[vars,time] !X(A(...)) | !X(B(...))`; `xor` adds the exactly-one part
`[vars,time] X(A(...)) | X(B(...)) | ...`, where X is HoldsAt for a fluent,
Happens for an event and nothing for a predicate (no time variable when every
symbol is a predicate). The symbols may take different argument sorts; the
variables are named by sort as the DEC reasoner names them, so two symbols
share an argument exactly when the DEC reasoner's formula shares it:

- mutex numbers every argument (`agent1`, `agent2` per sort, per symbol), so
  `mutex Push(agent), Pull(agent)` relates Push and Pull of the same agent;
- xor names an argument by its sort alone when the symbol has one argument of
  that sort, else numbers them, so `xor A(agent), B(agent)` shares the agent but
  `xor A(agent), B(agent,agent)` does not.

The xor disjunction is an ordinary sentence: it takes part in the completion of
`Happens`, as in the DEC reasoner. Each generated sentence is named after its
declaration (`mutex A, B`), which an unsatisfiable core shows.
"""

from __future__ import annotations

import itertools

from seecer.dec import ir
from seecer.dec.domain import Domain, Sentence, Symbol
from seecer.dec.errors import DecSemanticError


def _names(sorts: tuple[str, ...], always_number: bool) -> list[str]:
    """The DEC reasoner's variable names for a symbol's argument sorts."""
    count: dict[str, int] = {}
    for s in sorts:
        count[s] = count.get(s, 0) + 1
    seen: dict[str, int] = {}
    out = []
    for s in sorts:
        if not always_number and count[s] == 1:
            out.append(s)
        else:
            seen[s] = seen.get(s, 0) + 1
            out.append(f"{s}{seen[s]}")
    return out


def _atom(sym: Symbol, names: list[str], span) -> tuple[ir.FAtom, bool]:
    """The atom of a symbol over variables `names`, and whether it takes a time."""
    args = tuple(ir.TVar(n, s, span) for n, s in zip(names, sym.arg_sorts, strict=True))
    if sym.kind == "predicate":
        return ir.FAtom(sym.name, args, span), False
    term = ir.TCtor(sym.name, args, sym.sort, span)
    pred = "HoldsAt" if sym.sort == "fluent" else "Happens"
    return ir.FAtom(pred, (term, ir.TVar("time", "time", span)), span), True


def _quantified(body: ir.Formula, names: list[str], sorts: dict[str, str], timed: bool, span):
    variables = tuple((n, sorts[n]) for n in names)
    if timed:
        variables = (*variables, ("time", "time"))
    return ir.FQuant("forall", variables, body, span) if variables else body


def _symbols(dom: Domain, decl) -> list[Symbol]:
    out = []
    for name in decl.symbols:
        if name in dom.ignore:
            continue
        sym = dom.symbols.get(name)
        if sym is None or not (
            sym.kind == "predicate" or (sym.kind == "ctor" and sym.sort in ("fluent", "event"))
        ):
            raise DecSemanticError(f"'{name}' is not a fluent, event or predicate", decl.span)
        out.append(sym)
    return out


def exclusion_sentences(dom: Domain) -> list[Sentence]:
    """The sentences of every `mutex` and `xor` declaration of the domain."""
    out: list[Sentence] = []
    decls = [(d, False) for d in dom.mutex] + [(d, True) for d in dom.xor]
    for decl, exactly_one in decls:
        syms = _symbols(dom, decl)
        span = decl.span
        for a, b in itertools.permutations(syms, 2):
            na, nb = _names(a.arg_sorts, True), _names(b.arg_sorts, True)
            sorts = dict(zip(na, a.arg_sorts, strict=True))
            sorts.update(zip(nb, b.arg_sorts, strict=True))
            fa, ta = _atom(a, na, span)
            fb, tb = _atom(b, nb, span)
            names = list(dict.fromkeys(na + nb))
            body = ir.FOr((ir.FNot(fa, span), ir.FNot(fb, span)), span)
            f = _quantified(body, names, sorts, ta or tb, span)
            out.append(Sentence(f, None, span, name=f"mutex {a.name}, {b.name}"))
        if exactly_one and syms:
            atoms, names, sorts, timed = [], [], {}, False
            for s in syms:
                ns = _names(s.arg_sorts, False)
                sorts.update(zip(ns, s.arg_sorts, strict=True))
                names.extend(n for n in ns if n not in names)
                f, t = _atom(s, ns, span)
                atoms.append(f)
                timed = timed or t
            body = ir.FOr(tuple(atoms), span) if len(atoms) > 1 else atoms[0]
            f = _quantified(body, names, sorts, timed, span)
            out.append(Sentence(f, None, span, name="xor " + ", ".join(s.name for s in syms)))
    return out
