"""Counterexamples: a model of the environment and the sequence where properties fail.

For each failing property we name one failing instance: the bindings of the
property's top-level universal variables for which the body is false in the
model, and the timepoint (the time variable's value; `End`, the last timepoint,
for a goal without one).
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field

from seecer.dec import ir
from seecer.dec.cnf import GF
from seecer.dec.domain import Domain, Sentence
from seecer.dec.ground import Grounder, Out
from seecer.dec.ir import format_value
from seecer.dec.model import DecModel, listing_lines


def evaluate(g: GF, true: set[int] | frozenset[int], memo: dict[int, bool] | None = None) -> bool:
    """The value of a ground formula under an assignment (the set of true variables)."""
    if g is True or g is False:
        return g
    if isinstance(g, int):
        return (g in true) if g > 0 else (-g not in true)
    if memo is None:
        memo = {}
    cached = memo.get(g.serial)
    if cached is not None:
        return cached
    if g.op == "and":
        value = all(evaluate(k, true, memo) for k in g.kids)
    else:
        value = any(evaluate(k, true, memo) for k in g.kids)
    memo[g.serial] = value
    return value


@dataclass
class Violation:
    """One failing instance of a property."""

    property: str
    kind: str
    instance: dict[str, ir.Value]
    time: int | None
    sentence: Sentence | None = field(default=None, repr=False, compare=False)
    time_vars: tuple[str, ...] = field(default=(), compare=False)
    detail: str = field(default="", compare=False)  # a built-in property: what happened

    def instance_text(self) -> str:
        """The non-time variables (the timepoint is reported on its own)."""
        return ", ".join(
            f"{k}={format_value(v)}" for k, v in self.instance.items() if k not in self.time_vars
        )

    def describe(self) -> str:
        where = "" if self.time is None else f" at timepoint {self.time}"
        inst = self.instance_text()
        return f"{self.property} ({self.kind}) fails{where}" + (f" with {inst}" if inst else "")


def find_instance(
    dom: Domain, grounder: Grounder, prop: Sentence, true: set[int], horizon: int
) -> Violation | None:
    """The first binding of prop's universal prefix whose body fails under `true`.

    Bindings are tried earliest timepoint first (time variables outermost), then
    in the order of each sort's domain. None if no instance fails.
    """
    variables, body = ir.strip_forall(prop.formula)
    time_vars = [(n, s) for n, s in variables if dom.is_subsort(s, "time")]
    others = [(n, s) for n, s in variables if not dom.is_subsort(s, "time")]
    ordered = time_vars + others
    fn = grounder.compile(body, False)
    domains = [dom.domain(s) for _, s in ordered]
    names = [n for n, _ in ordered]
    memo: dict[int, bool] = {}
    for values in itertools.product(*domains):
        env = dict(zip(names, values, strict=True))
        try:
            g = fn(env)
        except Out:
            continue  # an instance outside the sorts: dropped, as when grounding
        if not evaluate(g, true, memo):
            continue
        instance = {n: env[n] for n, _ in variables}
        if time_vars:
            time: int | None = max(int(env[n]) for n, _ in time_vars)
        elif prop.kind == "goal":
            time = horizon
        else:
            time = None
        tv = tuple(n for n, _ in time_vars) if len(time_vars) == 1 else ()
        return Violation(prop.name or "?", prop.kind, instance, time, prop, tv)
    return None


@dataclass
class Counterexample:
    """A model of environment + sequence and the properties that fail in it."""

    model: DecModel
    violations: list[Violation]

    @property
    def horizon(self) -> int:
        return self.model.tmax

    def times(self) -> range:
        return range(self.model.tmin, self.model.tmax + 1)

    def initial_state(self) -> list[str]:
        return [format_value(f) for f in self.model.true_fluents(self.model.tmin)]

    def states(self) -> dict[str, list[str]]:
        return {str(t): [format_value(f) for f in self.model.true_fluents(t)] for t in self.times()}

    def happens(self) -> dict[str, list[str]]:
        return {str(t): [format_value(e) for e in self.model.happens(t)] for t in self.times()}

    def changes(self) -> dict[str, dict[str, list[str]]]:
        """Per timepoint after the first: the fluents that became false (-) and true (+)."""
        out: dict[str, dict[str, list[str]]] = {}
        prev = set(self.model.true_fluents(self.model.tmin))
        for t in self.times()[1:]:
            now = set(self.model.true_fluents(t))
            out[str(t)] = {
                "-": sorted(format_value(f) for f in prev - now),
                "+": sorted(format_value(f) for f in now - prev),
            }
            prev = now
        return out

    def listing(self) -> list[str]:
        """The timeline in the DEC reasoner's format (state at 0, then -F/+F and events)."""
        return listing_lines(self.model, timediff=True, showpred=False)
