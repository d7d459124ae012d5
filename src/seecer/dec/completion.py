"""The DEC reasoner's completion, computed per ground clause.

The DEC reasoner (decreasoner.c, `EEncodeCompletion`) completes a predicate P
on the clauses of the ground, simplified sentences: for each ground atom p of
P, every clause that has p positive supplies the body "the conjunction of the
negations of the clause's other literals"; then

- a unit clause `[p]` supplies no body (but p is found);
- if p is positive in no clause, p is false;
- otherwise p -> OR(bodies), when there is at least one body.

A labelled `completion L P` looks only at the clauses of the sentences labelled
L; an unlabelled one at the clauses of every sentence (labelled or not, and the
generated xor axioms) except the effect axioms. Several completion statements
of one predicate each add their own constraint.

seecer does not ground every sentence to find the clauses of p: each sentence's
matrix (under its universal prefix) is put in CNF once, symbolically, and every
positive P atom of a clause becomes a `ClauseDef` whose instances, unified with
p, are exactly the ground clauses with p positive. A literal that grounding
decides (a comparison, a constant) is static: a ground clause whose static
literals are all false and that has no other literal is a unit clause. An
instance that mentions a term outside its sorts anywhere in the sentence (not
only in the clause) is dropped, as the DEC reasoner drops it.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable
from dataclasses import dataclass, field

from seecer.dec import ir
from seecer.dec.cnf import GF, mk_and, mk_or
from seecer.dec.errors import DecSemanticError
from seecer.dec.instantiate import Out

Literal = tuple[ir.Formula, bool]

# How many clauses one sentence may have in CNF before seecer refuses to read
# completion definitions off it (an iff chain doubles them per connective).
MAX_CLAUSES = 4096


@dataclass
class ClauseDef:
    """One clause of a sentence in which `pred(head)` occurs positively.

    `others` are the clause's other literals (formula, polarity); `leaves` the
    atoms and comparisons of the whole sentence outside nested quantifiers (an
    instance where one of them mentions a term outside its sorts is dropped).
    Whether an instance is a unit clause is decided per instance (`status`).
    """

    pred: str
    head: tuple[ir.Term, ...]
    variables: tuple[tuple[str, str], ...]
    others: tuple[Literal, ...]
    leaves: tuple[ir.Formula, ...]
    label: str | None
    index: int
    compiled: dict = field(default_factory=dict, repr=False)


def _literal(f: ir.Formula, pol: bool) -> list[list[Literal]]:
    return [[(f, pol)]]


def clauses_of(f: ir.Formula, pol: bool = True) -> list[list[Literal]]:
    """The CNF of f (at polarity pol) as lists of literals.

    Atoms, comparisons, constants and nested quantifiers are literals; the
    connectives & | -> <-> ! are expanded (distributing | over &).
    """
    if isinstance(f, ir.FNot):
        return clauses_of(f.operand, not pol)
    if isinstance(f, ir.FBool):
        return [] if f.value == pol else [[]]
    if isinstance(f, (ir.FAnd, ir.FOr)):
        conj = isinstance(f, ir.FAnd) == pol
        parts = [clauses_of(p, pol) for p in f.parts]
        return _conj(parts) if conj else _disj(parts)
    if isinstance(f, ir.FImp):
        left, right = clauses_of(f.left, not pol), clauses_of(f.right, pol)
        return _disj([left, right]) if pol else _conj([left, right])
    if isinstance(f, ir.FIff):
        a, b = f.left, f.right
        if pol:  # (!a | b) & (a | !b)
            return _conj(
                [
                    _disj([clauses_of(a, False), clauses_of(b, True)]),
                    _disj([clauses_of(a, True), clauses_of(b, False)]),
                ]
            )
        # (a | b) & (!a | !b)
        return _conj(
            [
                _disj([clauses_of(a, True), clauses_of(b, True)]),
                _disj([clauses_of(a, False), clauses_of(b, False)]),
            ]
        )
    return _literal(f, pol)


def _conj(parts: list[list[list[Literal]]]) -> list[list[Literal]]:
    out = [c for p in parts for c in p]
    if len(out) > MAX_CLAUSES:
        raise _TooBig
    return out


def _disj(parts: list[list[list[Literal]]]) -> list[list[Literal]]:
    out: list[list[Literal]] = [[]]
    for p in parts:
        out = [a + b for a in out for b in p]
        if len(out) > MAX_CLAUSES:
            raise _TooBig
    return out


class _TooBig(Exception):
    pass


def _leaves(f: ir.Formula) -> list[ir.Formula]:
    """Atoms and comparisons of f outside nested quantifiers."""
    if isinstance(f, (ir.FAtom, ir.FCmp)):
        return [f]
    if isinstance(f, ir.FNot):
        return _leaves(f.operand)
    if isinstance(f, (ir.FAnd, ir.FOr)):
        return [g for p in f.parts for g in _leaves(p)]
    if isinstance(f, (ir.FImp, ir.FIff)):
        return _leaves(f.left) + _leaves(f.right)
    return []


def _positive_inside(f: ir.Formula, pred: str, pol: bool) -> bool:
    """Does pred occur positively (in CNF) inside f? (An iff counts both ways.)"""
    if isinstance(f, ir.FAtom):
        return pol and f.pred == pred
    if isinstance(f, ir.FNot):
        return _positive_inside(f.operand, pred, not pol)
    if isinstance(f, (ir.FAnd, ir.FOr)):
        return any(_positive_inside(p, pred, pol) for p in f.parts)
    if isinstance(f, ir.FImp):
        return _positive_inside(f.left, pred, not pol) or _positive_inside(f.right, pred, pol)
    if isinstance(f, ir.FIff):
        return any(_positive_inside(g, pred, p) for g in (f.left, f.right) for p in (True, False))
    if isinstance(f, ir.FQuant):
        return _positive_inside(f.body, pred, pol)
    return False


def is_static(f: ir.Formula) -> bool:
    """Is a literal decided while grounding (so the DEC reasoner simplifies it away)?"""
    return isinstance(f, (ir.FCmp, ir.FBool))


def clause_defs(
    f: ir.Formula, pred: str, label: str | None, first_index: int, span
) -> list[ClauseDef]:
    """The `ClauseDef`s of pred in a sentence (empty when pred is not positive in it)."""
    variables, matrix = ir.strip_forall(f)
    if not _positive_inside(matrix, pred, True):
        return []
    try:
        clauses = clauses_of(matrix)
        found = [d for c in clauses for d in _defs_in_clause(c, pred)]
    except _TooBig:
        raise DecSemanticError(
            f"this sentence has more than {MAX_CLAUSES} clauses in CNF: "
            f"cannot read the completion of {pred} off it",
            span,
        ) from None
    leaves = tuple(_leaves(matrix))
    out: list[ClauseDef] = []
    for atom, others, extra_vars, extra_leaves in found:
        head, conds, fresh = normalize_head(atom.args)
        out.append(
            ClauseDef(
                pred,
                head,
                tuple(variables) + extra_vars + fresh,
                tuple(others) + tuple((c, False) for c in conds),
                leaves + extra_leaves,
                label,
                first_index + len(out),
            )
        )
    return out


_Found = tuple[ir.FAtom, list[Literal], tuple[tuple[str, str], ...], tuple[ir.Formula, ...]]


def _defs_in_clause(clause: list[Literal], pred: str) -> list[_Found]:
    """Each positive occurrence of pred in a clause: the atom, the clause's other
    literals, and the variables and leaves of the nested quantifiers it lies in.

    A nested quantifier expands, when ground, into a conjunction (universal) or a
    disjunction (existential) of its instances. In the ground CNF, the clauses
    with the atom positive inside the instance v0 of an existential `{v} phi`
    also hold one clause of every other instance, so their bodies add
    `!{v'} (v' != v0 & phi(v'))`; a universal adds nothing.
    """
    out: list[_Found] = []
    for i, (g, pol) in enumerate(clause):
        rest = [lit for j, lit in enumerate(clause) if j != i]
        if isinstance(g, ir.FAtom):
            if pol and g.pred == pred:
                out.append((g, rest, (), ()))
            continue
        if not (isinstance(g, ir.FQuant) and _positive_inside(g, pred, pol)):
            continue
        existential = (g.kind == "exists") == pol
        inner = clauses_of(g.body, pol)
        extra: list[Literal] = []
        if existential:
            extra.append((_other_instances(g, pol), True))
        leaves = tuple(_leaves(g.body))
        for ic in inner:
            for atom, others, xv, xl in _defs_in_clause(ic, pred):
                out.append((atom, rest + others + extra, tuple(g.variables) + xv, leaves + xl))
    return out


def _other_instances(q: ir.FQuant, pol: bool) -> ir.Formula:
    """`{v'} (v' != v & phi(v'))` for the quantifier `{v} phi` read at polarity pol."""
    mapping = {n: f"{n}_other" for n, _ in q.variables}
    body = rename(q.body, mapping)
    if not pol:
        body = ir.FNot(body, q.span)
    differ: list[ir.Formula] = [
        ir.FCmp("!=", ir.TVar(mapping[n], s, q.span), ir.TVar(n, s, q.span), q.span)
        for n, s in q.variables
    ]
    distinct = differ[0] if len(differ) == 1 else ir.FOr(tuple(differ), q.span)
    variables = tuple((mapping[n], s) for n, s in q.variables)
    return ir.FQuant("exists", variables, ir.FAnd((distinct, body), q.span), q.span)


def rename(f: ir.Formula, mapping: dict[str, str]) -> ir.Formula:
    """f with its free variables renamed by mapping."""
    if isinstance(f, ir.FAtom):
        return ir.FAtom(f.pred, tuple(_rename_term(a, mapping) for a in f.args), f.span)
    if isinstance(f, ir.FCmp):
        return ir.FCmp(f.op, _rename_term(f.left, mapping), _rename_term(f.right, mapping), f.span)
    if isinstance(f, ir.FNot):
        return ir.FNot(rename(f.operand, mapping), f.span)
    if isinstance(f, ir.FAnd):
        return ir.FAnd(tuple(rename(p, mapping) for p in f.parts), f.span)
    if isinstance(f, ir.FOr):
        return ir.FOr(tuple(rename(p, mapping) for p in f.parts), f.span)
    if isinstance(f, ir.FImp):
        return ir.FImp(rename(f.left, mapping), rename(f.right, mapping), f.span)
    if isinstance(f, ir.FIff):
        return ir.FIff(rename(f.left, mapping), rename(f.right, mapping), f.span)
    if isinstance(f, ir.FQuant):
        inner = {k: v for k, v in mapping.items() if k not in {n for n, _ in f.variables}}
        return ir.FQuant(f.kind, f.variables, rename(f.body, inner), f.span)
    return f


def _rename_term(t: ir.Term, mapping: dict[str, str]) -> ir.Term:
    if isinstance(t, ir.TVar):
        return ir.TVar(mapping.get(t.name, t.name), t.sort, t.span)
    if isinstance(t, ir.TCtor):
        return ir.TCtor(t.name, tuple(_rename_term(a, mapping) for a in t.args), t.sort, t.span)
    if isinstance(t, ir.TFunc):
        return ir.TFunc(t.name, tuple(_rename_term(a, mapping) for a in t.args), t.sort, t.span)
    if isinstance(t, ir.TArith):
        left, right = _rename_term(t.left, mapping), _rename_term(t.right, mapping)
        return ir.TArith(t.op, left, right, t.sort, t.span)
    if isinstance(t, ir.TNeg):
        return ir.TNeg(_rename_term(t.operand, mapping), t.sort, t.span)
    return t


def normalize_head(
    args: tuple[ir.Term, ...],
) -> tuple[tuple[ir.Term, ...], list[ir.Formula], tuple[tuple[str, str], ...]]:
    """Replace function terms in head arguments by fresh variables.

    `P(Home(room))` becomes `P(_h0)` with the condition `_h0 = Home(room)`, so a
    ground atom is matched by binding `_h0` and solving the table for `room`.
    Returns the new arguments, the conditions and the fresh (name, sort) pairs.
    """
    conds: list[ir.Formula] = []
    fresh: list[tuple[str, str]] = []

    def walk(t: ir.Term) -> ir.Term:
        if isinstance(t, ir.TFunc) or (isinstance(t, ir.TArith) and _unsolvable(t)):
            name = f"_h{len(fresh)}"
            fresh.append((name, t.sort))
            var = ir.TVar(name, t.sort, t.span)
            conds.append(ir.FCmp("=", var, t, t.span))
            return var
        if isinstance(t, ir.TCtor):
            return ir.TCtor(t.name, tuple(walk(a) for a in t.args), t.sort, t.span)
        return t

    new = tuple(walk(a) for a in args)
    return new, conds, tuple(fresh)


def _unsolvable(t: ir.TArith) -> bool:
    """An arithmetic head argument that unification cannot solve for its variable."""
    if t.op not in ("+", "-"):
        return True
    vl, vr = ir.term_vars(t.left), ir.term_vars(t.right)
    if t.op == "+" and (isinstance(t.left, ir.TVar) and not vr):
        return False
    if t.op == "+" and (isinstance(t.right, ir.TVar) and not vl):
        return False
    if t.op == "-" and isinstance(t.left, ir.TVar) and not vr:
        return False
    return bool(vl | vr)


@dataclass
class Status:
    """What the clauses of one completion say about one ground atom p.

    `unit`: some clause is the unit clause [p]; `nonunit`: some clause has other
    literals; `body`: the disjunction of those clauses' bodies.
    """

    unit: bool = False
    nonunit: bool = False
    body: GF = False


class _Compiled:
    """The closures of a ClauseDef for one set of head-bound variables.

    `others`: per other literal, whether it is static or an atom, and a closure
    computing its negation (the clause's body part).
    """

    def __init__(self, g, d: ClauseDef, bound: frozenset[str]) -> None:
        self.rest = [(n, s) for n, s in d.variables if n not in bound]
        self.guards: list[Callable] = [_guard(g, leaf) for leaf in d.leaves]
        self.static = [g.compile(h, not p) for h, p in d.others if is_static(h)]
        self.dynamic = [
            (isinstance(h, ir.FAtom) and h.pred not in g._computed, g.compile(h, not p))
            for h, p in d.others
            if not is_static(h)
        ]


def _guard(g, leaf: ir.Formula) -> Callable:
    """A closure raising Out when the leaf mentions a term outside its sorts."""
    if isinstance(leaf, ir.FCmp):
        return g.compile(leaf, True)
    assert isinstance(leaf, ir.FAtom)
    sym = g.dom.symbols[leaf.pred]
    fns = g._checked_args(leaf.args, sym.arg_sorts)
    is_happens = leaf.pred == "Happens"

    def check(env) -> None:
        args = [fn(env) for fn in fns]
        if is_happens and args[1] + 1 > g.tmax:
            g.truncated = True
            raise Out

    return check


def status(g, defs: list[ClauseDef], args: tuple) -> Status:
    """The Status of the ground atom (pred, args) under the clauses `defs`.

    Per ground clause: a true static literal satisfies it (it is gone); an atom
    literal stays a literal of the clause even when seecer knows its value (the
    DEC reasoner keeps it as a proposition), unless it is p itself (duplicate
    literals are merged); a nested quantifier that grounds to a constant is
    simplified away. A clause left with p alone is a unit clause.
    """
    out = Status()
    bodies: list[GF] = []
    dom = g.dom
    key = (defs[0].pred, args) if defs else None
    for d in defs:
        env: dict = {}
        if not g._unify_all(d.head, args, env):
            continue
        bound = frozenset(env)
        c = d.compiled.get(bound)
        if c is None:
            c = _Compiled(g, d, bound)
            d.compiled[bound] = c
        names = [n for n, _ in c.rest]
        for combo in itertools.product(*[dom.domain(s) for _, s in c.rest]):
            inst = dict(env)
            inst.update(zip(names, combo, strict=True))
            try:
                for guard in c.guards:
                    guard(inst)
                if not all(fn(inst) is True for fn in c.static):
                    continue  # a static literal is true: the clause is satisfied
                parts: list[GF] = []
                satisfied = False
                for is_atom, fn in c.dynamic:
                    v = fn(inst)
                    if not is_atom and isinstance(v, bool):
                        if v is False:
                            satisfied = True
                            break
                        continue
                    parts.append(v)
            except Out:
                continue
            if satisfied:
                continue
            pv = g.pool.ids.get(key)
            if pv is not None:
                parts = [v for v in parts if v != -pv]
            if not parts:
                out.unit = True
                continue
            out.nonunit = True
            body = mk_and(parts)
            if body is True:
                out.body = True
                return out
            bodies.append(body)
    out.body = mk_or(bodies)
    return out
