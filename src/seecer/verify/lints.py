"""Warnings about plans that are legal but almost certainly not what was meant.

They never change a verdict or an exit code; `seecer verify` prints them on
stderr as `file:line:col: warning: ...` before it runs the plan.

- A keyword in a comparison (`eq`, `eql`, `equal`, `equalp`) that names no
  constant of the environment: a value from the environment is a keyword of one
  of its constants, so `(eq ?place :hal-shelf)` is false for every such value.
- A designator property that no argument of the designator's event reads: it
  has no effect on what the verification sees (`(speed fast)` when the event is
  `Going(robotpose)`), which usually means a misspelt key or a missing binding.
  A binding lists the properties an event deliberately leaves out under
  `[events.NAME] ignore = [...]`.
- A name given to `--only` that names no property (of the environment, nor a
  built-in one of plans): it is dropped; when no name is left, every property is
  checked (never fewer than asked for, so no verdict becomes Safe by a typo).
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable, Iterator, Sequence

from seecer.cpl.forms import Form, Keyword, SList, Symbol, head_name
from seecer.dec.domain import Domain
from seecer.verify.binding import Binding, Mapper, _norm_key, camel

COMPARISONS = {"EQ", "EQL", "EQUAL", "EQUALP"}
QUOTES = {"QUOTE", "QUASIQUOTE", "FUNCTION"}


def _forms(forms: Iterable[Form]) -> Iterator[SList]:
    """Every list form, outside quoted data."""
    for f in forms:
        if not isinstance(f, SList):
            continue
        if head_name(f) in QUOTES:
            continue
        yield f
        yield from _forms(f.items)


def _constant_for(mapper: Mapper, kw: Keyword) -> tuple[bool, str]:
    """Does the keyword name a constant (binding, exact spelling or convention)?
    With the constant looked for."""
    b = mapper.binding.constants.get(kw.name)
    if b is not None:
        return b in mapper.dom.constants, b
    if kw.name in mapper._keyword_const:
        return True, mapper._keyword_const[kw.name]
    name = camel(kw.name)
    return name in mapper.dom.constants, name


def _keyword_lints(mapper: Mapper, form: SList) -> Iterator[str]:
    for arg in form.items[1:]:
        if not isinstance(arg, Keyword):
            continue
        ok, name = _constant_for(mapper, arg)
        if ok:
            continue
        close = difflib.get_close_matches(name, list(mapper.dom.constants), n=1, cutoff=0.75)
        hint = f"; did you mean {close[0]}?" if close else ""
        yield (
            f"{arg.span}: warning: {arg} names no constant of the environment (looked for "
            f"{name}{hint}), so ({form.items[0]} ... {arg}) is false for every value the "
            "environment gives"
        )


def _designator_lints(mapper: Mapper, form: SList) -> Iterator[str]:
    props = [p for p in form.items[2:] if isinstance(p, SList) and len(p.items) == 2]
    keys = {p.items[0].name.lower(): p for p in props if isinstance(p.items[0], Symbol | Keyword)}
    dtype = keys.get("type")
    if dtype is None or not isinstance(dtype.items[1], Symbol | Keyword):
        return
    tname = dtype.items[1].name
    event = mapper.binding.event_names.get(_norm_key(tname)) or camel(tname)
    sym = mapper.dom.symbols.get(event)
    if sym is None or sym.kind != "ctor" or sym.sort != "event":
        return  # not an action's designator (or an error reported when performed)
    reads = mapper.binding.events.get(event) or list(sym.arg_sorts)
    wanted = {_norm_key(r) for r in [*reads, *mapper.binding.ignored.get(event, [])]}
    shown = f"{event}({', '.join(sym.arg_sorts)})"
    for key, prop in keys.items():
        if key == "type" or _norm_key(key) in wanted:
            continue
        yield (
            f"{prop.span}: warning: designator property '{key}' is read by no argument of "
            f"event {shown} (it has no effect on the verification; map it with "
            f"[events.{event}] args = [...] in the binding, or list it there under ignore)"
        )


def lint_plan(forms: Iterable[Form], dom: Domain, binding: Binding) -> list[str]:
    """The warnings for a plan's forms (as `seecer.cpl.reader.read_file` gives them)."""
    mapper = Mapper(dom, binding)
    out: list[str] = []
    for f in _forms(forms):
        head = head_name(f)
        if head in COMPARISONS:
            out.extend(_keyword_lints(mapper, f))
        elif head in ("A", "AN") and len(f.items) >= 2:
            sym = f.items[0]
            if isinstance(sym, Symbol) and (sym.package or "").upper() == "DESIG":
                out.extend(_designator_lints(mapper, f))
    return list(dict.fromkeys(out))


def only_lint(
    dom: Domain, only: Sequence[str] | None, builtins: Iterable[str] = ()
) -> tuple[list[str] | None, list[str]]:
    """The `--only` names to check and the warnings for those that name no property
    of `dom` nor a built-in one; None (every property) when no name is left."""
    if not only:
        return None, []
    builtins = list(builtins)
    props = sorted({p.name for p in dom.properties if p.name})
    known = set(props) | set(builtins)
    unknown = [n for n in dict.fromkeys(only) if n not in known]
    if not unknown:
        return list(only), []
    kept = [n for n in only if n in known]
    plural = "properties" if len(unknown) > 1 else "property"
    has = f"the environment has: {', '.join(props)}" if props else "the environment has none"
    if builtins:
        has += f"; built-in: {', '.join(builtins)}"
    what = ("it is" if len(unknown) == 1 else "they are") + " ignored"
    if not kept:
        what = "checking every property"
    names = ", ".join(repr(n) for n in unknown)
    return kept or None, [f"warning: --only: no {plural} named {names} ({has}); {what}"]
