"""SAT back end: solve an encoding, enumerate its models, explain unsatisfiability."""

from __future__ import annotations

import time as _time
from dataclasses import dataclass, field

from pysat.solvers import Solver

from seecer.dec.encode import Encoding
from seecer.dec.model import DecModel

DEFAULT_SOLVER = "cadical153"


@dataclass
class SolveResult:
    models: list[DecModel] = field(default_factory=list)
    exhausted: bool = True
    seconds: float = 0.0
    core: list[int] = field(default_factory=list)


def decode(enc: Encoding, assignment: list[int] | set[int], shown: list[int]) -> DecModel:
    """Read the truth values of the shown atoms (and the fixed ones) from a SAT model."""
    true = set(assignment) if not isinstance(assignment, set) else assignment
    keys = enc.pool.keys
    values: dict[tuple, bool] = dict(enc.grounder.fixed)
    for v in shown:
        values[keys[v]] = v in true  # type: ignore[index]
    return DecModel(values, enc.grounder.tmin, enc.grounder.tmax)


def enumerate_models(enc: Encoding, limit: int = 10, solver: str = DEFAULT_SOLVER) -> SolveResult:
    """Up to `limit` models (0: all), distinct on the shown atoms; blocks each found one."""
    start = _time.perf_counter()
    shown = enc.shown_vars()
    result = SolveResult()
    with Solver(name=solver, bootstrap_with=enc.clauses) as s:
        while True:
            if limit and len(result.models) >= limit:
                result.exhausted = False
                break
            if not s.solve():
                result.exhausted = True
                break
            model = s.get_model()
            true = {lit for lit in model if lit > 0}
            result.models.append(decode(enc, true, shown))
            block = [-v if v in true else v for v in shown]
            if not block:
                result.exhausted = True
                break
            s.add_clause(block)
    result.seconds = _time.perf_counter() - start
    return result


def unsat_core(enc: Encoding, solver: str = DEFAULT_SOLVER) -> list[int]:
    """Indices of source sentences in an unsatisfiable core (-2 stands for the DEC axioms)."""
    origins = enc.cnf.origins
    groups = sorted(set(origins))
    top = enc.num_vars
    selector = {o: top + 1 + i for i, o in enumerate(groups)}
    with Solver(name=solver) as s:
        for clause, o in zip(enc.clauses, origins, strict=True):
            s.add_clause(clause + [-selector[o]])
        if s.solve(assumptions=list(selector.values())):
            return []
        core = set(s.get_core() or [])
    back = {v: o for o, v in selector.items()}
    return sorted(back[v] for v in core if v in back)
