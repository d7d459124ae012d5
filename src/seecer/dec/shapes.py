"""The shapes the grounder and the grounding budget plan loops from: the parts
whose conjunction (or disjunction) a formula is, and a quantifier as one loop."""

from __future__ import annotations

from seecer.dec import ir


def quant_pieces(
    f: ir.FQuant, pol: bool
) -> tuple[bool, list[tuple[str, str]], list[tuple[ir.Formula, bool]]]:
    """A quantifier as one loop: whether it enumerates universally (at polarity
    `pol`), its variables (directly nested quantifiers of the same mode merged in),
    and the pieces of its body (disjuncts of a universal loop, conjuncts of an
    existential one) with their polarities. The grounder and the grounding budget
    both plan loops from this."""
    universal = (f.kind == "forall") == pol
    variables = list(f.variables)
    body = f.body
    while isinstance(body, ir.FQuant) and ((body.kind == "forall") == pol) == universal:
        variables.extend(body.variables)
        body = body.body
    pieces = disjuncts(body, pol) if universal else conjuncts(body, pol)
    return universal, variables, pieces


def conjuncts(f: ir.Formula, pol: bool) -> list[tuple[ir.Formula, bool]]:
    """Parts whose conjunction is f (at polarity pol)."""
    if isinstance(f, ir.FNot):
        return conjuncts(f.operand, not pol)
    if isinstance(f, ir.FAnd) and pol:
        return [c for p in f.parts for c in conjuncts(p, True)]
    if isinstance(f, ir.FOr) and not pol:
        return [c for p in f.parts for c in conjuncts(p, False)]
    if isinstance(f, ir.FImp) and not pol:
        return conjuncts(f.left, True) + conjuncts(f.right, False)
    if isinstance(f, ir.FIff) and pol:
        return [(ir.FImp(f.left, f.right), True), (ir.FImp(f.right, f.left), True)]
    return [(f, pol)]


def disjuncts(f: ir.Formula, pol: bool) -> list[tuple[ir.Formula, bool]]:
    """Parts whose disjunction is f (at polarity pol)."""
    if isinstance(f, ir.FNot):
        return disjuncts(f.operand, not pol)
    if isinstance(f, ir.FOr) and pol:
        return [c for p in f.parts for c in disjuncts(p, True)]
    if isinstance(f, ir.FAnd) and not pol:
        return [c for p in f.parts for c in disjuncts(p, False)]
    if isinstance(f, ir.FImp) and pol:
        return disjuncts(f.left, False) + disjuncts(f.right, True)
    if isinstance(f, ir.FIff) and not pol:
        return [
            (ir.FAnd((f.left, ir.FNot(f.right))), True),
            (ir.FAnd((ir.FNot(f.left), f.right)), True),
        ]
    return [(f, pol)]
