"""What a plan verification is asked: the entry function and its inputs, and the
properties to check (the environment's and the built-in ones)."""

from __future__ import annotations

from typing import Any

from seecer.cpl import core as c
from seecer.dec.domain import Domain, Sentence
from seecer.errors import SeecerError
from seecer.symex.decide import Brancher
from seecer.symex.engine import SymbolicInterpreter
from seecer.symex.values import TRUE, SymChoice
from seecer.verify.binding import Mapper, camel
from seecer.verify.plan_result import BUILTINS, PlanOptions
from seecer.verify.properties import select_properties
from seecer.verify.world import PlanWorld


def selected_properties(dom: Domain, options: PlanOptions) -> tuple[list[Sentence], list[str]]:
    """The environment's properties and the built-in ones to check: `--only` names
    either kind (only built-ins named: no environment property); `--allow-failure`
    turns the built-ins off."""
    only = options.only
    if not only:
        return select_properties(dom, None), [] if options.allow_failure else list(BUILTINS)
    named = [n for n in only if n in BUILTINS]
    others = [n for n in only if n not in BUILTINS]
    props = select_properties(dom, others) if others or not named else []
    builtins = [] if options.allow_failure else [n for n in BUILTINS if n in named]
    return props, builtins


def check_entry(program: Any, options: PlanOptions) -> None:
    """The entry function exists and `--input` gives exactly its parameters."""
    name = options.entry.upper()
    fn = program.functions.get(name)
    if fn is None:
        raise SeecerError(f"the plan has no function {options.entry} (use --entry)")
    params = fn.params
    given = {k.upper(): v for k, v in options.inputs.items()}
    for p in params.required:
        if p not in given:
            raise SeecerError(
                f"entry function {options.entry} needs --input {p.lower()}=SORT or VALUE",
                fn.span,
            )
    for k in given:
        if k not in params.required and k not in [n for n, _ in params.optional]:
            raise SeecerError(f"--input {k.lower()}: {options.entry} has no such parameter")


def entry_inputs(program: Any, options: PlanOptions, mapper: Mapper, brancher: Brancher) -> list:
    """The entry function's arguments on the current path.

    An input over a sort is decided first, one path per value: its options'
    conditions are all TRUE (nothing in the environment tells them apart), so
    lifted over (`(eq a :b)`), it would be every value at once."""
    fn = program.functions[options.entry.upper()]
    given = {k.upper(): v for k, v in options.inputs.items()}
    names = list(fn.params.required) + [n for n, _ in fn.params.optional if n in given]
    values = [_input_value(n, given[n], mapper) for n in names]
    return [brancher.choose(v, fn.span) if isinstance(v, SymChoice) else v for v in values]


def _input_value(name: str, spec: str, mapper: Mapper) -> Any:
    dom = mapper.dom
    if spec in dom.sorts:
        values = dom.domain(spec)
        if not values:
            raise SeecerError(f"--input {name.lower()}={spec}: the sort has no values")
        return SymChoice(
            spec,
            tuple((mapper.to_plan(v), TRUE) for v in values),
            f"input {name.lower()}",
        )
    try:
        return int(spec)
    except ValueError:
        pass
    const = spec if spec in dom.constants else camel(spec)
    if const not in dom.constants:
        raise SeecerError(f"--input {name.lower()}={spec}: neither a sort nor a constant")
    return mapper.to_plan(const)


def interpreter(
    program: c.Program, world: PlanWorld, brancher: Brancher, options: PlanOptions, cache: dict
) -> SymbolicInterpreter:
    """The symbolic interpreter of one run, with the merges the options allow.
    Branches that perform are merged only where padding is exact (`world.pads`),
    and not with --all: it reports a counterexample per path, and a merged path
    stops at its first."""
    interp = SymbolicInterpreter(program, world, brancher, options.max_steps, cache)
    interp.merge_branches = options.merge
    interp.merge_assignments = options.merge and options.merge_assignments
    interp.merge_performs = interp.merge_assignments and not options.all and world.pads()
    interp.merge_heuristic = not options.merge_all
    return interp
