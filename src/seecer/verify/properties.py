"""Safety and goal properties: selection, validation, and their violations as ground formulas.

A property is a closed formula the checker already typed (`Domain.properties`):

- `safety Name: F.` must hold at every timepoint of the execution. Its time
  variables range over the horizon 0..n like any other sentence's, and an
  instance mentioning a timepoint outside 0..n (`time+1` at n, `Happens` at n)
  is dropped, as everywhere in DEC.
- `goal Name: F.` must hold when the execution ends; `End` is the last timepoint n.

The violation of a property is its grounding at polarity False: a ground
formula that is true exactly in the models where the property fails.
"""

from __future__ import annotations

from collections.abc import Iterable

from seecer.dec.cnf import GF
from seecer.dec.domain import Domain, Sentence
from seecer.dec.ground import Grounder, Out
from seecer.dec.pretty import show_formula
from seecer.errors import SeecerError

KINDS = ("safety", "goal")


def select_properties(dom: Domain, only: Iterable[str] | None = None) -> list[Sentence]:
    """The properties to check, in file order; `only` restricts them by name.

    Raises SeecerError (exit 2) when the domain has no properties, when two share
    a name, or when a name given in `only` is not a property.
    """
    props = list(dom.properties)
    seen: dict[str, Sentence] = {}
    for p in props:
        if p.kind not in KINDS:  # pragma: no cover - the parser only makes these kinds
            raise SeecerError(f"unknown property kind '{p.kind}'", p.span)
        assert p.name is not None
        first = seen.get(p.name)
        if first is not None:
            raise SeecerError(f"property '{p.name}' declared twice (first at {first.span})", p.span)
        seen[p.name] = p
    if not props:
        files = dom.files[0] if dom.files else "the environment"
        raise SeecerError(
            f"{files} declares no properties to check "
            "(add `safety Name: formula.` or `goal Name: formula.`)"
        )
    if only is None:
        return props
    wanted = list(dict.fromkeys(only))
    if not wanted:
        return props
    unknown = [n for n in wanted if n not in seen]
    if unknown:
        names = ", ".join(sorted(seen))
        plural = "properties" if len(unknown) > 1 else "property"
        raise SeecerError(
            f"--only: no {plural} named {', '.join(repr(n) for n in unknown)} "
            f"(the environment has: {names})"
        )
    return [p for p in props if p.name in wanted]


def violation(grounder: Grounder, prop: Sentence) -> GF:
    """The ground formula true exactly when `prop` fails over the grounder's horizon."""
    try:
        return grounder.compile(prop.formula, False)({})
    except Out:
        # The whole (ground) property mentions an atom outside its sorts: dropped.
        return False


def property_text(prop: Sentence, limit: int = 160) -> str:
    """The property's formula as written (shortened for one-line reports)."""
    if prop.source is None:
        return ""
    text = show_formula(prop.source)
    return text if len(text) <= limit else text[: limit - 3] + "..."
