"""The DEC reasoner's entry points: load a domain, encode it, find its models."""

from __future__ import annotations

import time as _time
from collections.abc import Sequence
from dataclasses import dataclass, field

from seecer.dec.check import build_domain
from seecer.dec.domain import Domain
from seecer.dec.encode import Encoding, encode
from seecer.dec.loader import FOUNDATIONS_DIR, load_program
from seecer.dec.model import DecModel
from seecer.dec.parser import parse_file
from seecer.dec.solve import DEFAULT_SOLVER, enumerate_models, unsat_core
from seecer.dec.syntax import OptionDecl


def load_domain(path: str, include_dirs: Sequence[str] = ()) -> Domain:
    """Parse a `.e` file with its loads and check it into a Domain."""
    program = load_program(path, include_dirs)
    statements = list(program.statements)
    files = list(program.files)
    trajectory = any(
        isinstance(s, OptionDecl) and s.name == "trajectory" and s.value.lower() == "on"
        for s in statements
    )
    if (trajectory or _uses_trajectories(statements)) and not any(
        f.endswith("ECTraj.e") for f in files
    ):
        traj = FOUNDATIONS_DIR / "ECTraj.e"
        statements.extend(parse_file(traj).statements)
        files.append(str(traj))
    return build_domain(statements, files)


def _uses_trajectories(statements) -> bool:
    """Does some sentence mention Trajectory or AntiTrajectory (then ECTraj applies)?"""
    from seecer.dec import syntax as st

    def walk(f) -> bool:
        if isinstance(f, st.Atom):
            return f.pred in ("Trajectory", "AntiTrajectory")
        if isinstance(f, st.Not):
            return walk(f.operand)
        if isinstance(f, st.Binary):
            return walk(f.left) or walk(f.right)
        if isinstance(f, st.Quant):
            return walk(f.body)
        return False

    return any(isinstance(s, st.FormulaStmt) and walk(s.formula) for s in statements)


@dataclass
class RunResult:
    """What one run of the reasoner found."""

    domain: Domain
    encoding: Encoding
    models: list[DecModel]
    exhausted: bool
    encode_seconds: float
    solve_seconds: float
    core: list[int] = field(default_factory=list)

    @property
    def count(self) -> int:
        return len(self.models)


def run(
    domain: Domain, max_models: int = 10, explain: bool = True, solver: str = DEFAULT_SOLVER
) -> RunResult:
    """Encode a domain and enumerate up to max_models models (0 = all)."""
    start = _time.perf_counter()
    enc = encode(domain)
    encode_seconds = _time.perf_counter() - start
    result = enumerate_models(enc, max_models, solver)
    core: list[int] = []
    if not result.models and explain:
        core = unsat_core(enc, solver)
    return RunResult(
        domain, enc, result.models, result.exhausted, encode_seconds, result.seconds, core
    )
