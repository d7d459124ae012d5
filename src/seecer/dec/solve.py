"""SAT back end: solve an encoding, enumerate its models, explain unsatisfiability."""

from __future__ import annotations

import time as _time
from dataclasses import dataclass, field

from seecer.dec import sat
from seecer.dec.backends import make_backend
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
    backend = make_backend("pysat", solver, watch=False)
    try:
        backend.add_clauses(enc.clauses)
        result.exhausted = sat.enumerate_models(
            backend, shown, limit, lambda true: result.models.append(decode(enc, true, shown))
        )
    finally:
        backend.close()
    result.seconds = _time.perf_counter() - start
    return result


def unsat_core(enc: Encoding, solver: str = DEFAULT_SOLVER) -> list[int]:
    """Indices of source sentences in an unsatisfiable core (-2 stands for the DEC axioms)."""
    backend = make_backend("pysat", solver, watch=False)
    try:
        tagged = zip(enc.clauses, enc.cnf.origins, strict=True)
        return sat.unsat_core(backend, tagged, enc.num_vars)
    finally:
        backend.close()
