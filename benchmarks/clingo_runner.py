"""Run the clingo (ASP) encodings of the ECASP benchmark problems.

Usage from other benchmark code::

    from benchmarks.clingo_runner import run_clingo
    res = run_clingo("Yale", Path(".../benchmarks-ecasp/Yale40.e"))

Each run happens in a fresh child Python process (``benchmarks/_clingo_worker.py``
calling the clingo Python API), so the reported peak memory belongs to that run
alone.  ``seconds`` is the wall time of grounding + solving up to the first
model, measured inside the child (interpreter start-up and ``import clingo``
excluded).  ``peak_mb`` is the child's peak RSS (ru_maxrss, includes the
~18 MB of a bare Python + clingo process; see ``base_mb``).
"""

from __future__ import annotations

import json
import os
import resource
import subprocess
import sys
from pathlib import Path
from typing import Any

HERE = Path(__file__).resolve().parent
CLINGO_DIR = HERE / "clingo"
WORKER = HERE / "_clingo_worker.py"

DEC = "dec.lp"
TRAJ = "traj.lp"
CAUSAL = "causal.lp"


def _inst(domain: str, *extra: str, **consts: int) -> dict[str, Any]:
    return {"files": [DEC, *extra, f"{domain}.lp"], "consts": consts}


# benchmark .e file stem -> clingo files (relative to benchmarks/clingo) and constants.
# Constants mirror the .e file: range time 0 maxtime, range height/offset, narrative times.
INSTANCES: dict[str, dict[str, Any]] = {
    "ChessBoard2": _inst("ChessBoard", maxtime=2, t_throw=1),
    "ChessBoard40": _inst("ChessBoard", maxtime=40, t_throw=35),
    "CoinToss4": _inst("CoinToss", maxtime=4, t_toss1=1, t_toss2=2, t_toss3=3),
    "CoinToss40": _inst("CoinToss", maxtime=40, t_toss1=10, t_toss2=20, t_toss3=30),
    "DeadOrAlive3": _inst("DeadOrAlive", maxtime=3, t_load=0, t_sneeze=1, t_shoot=2),
    "DeadOrAlive40": _inst("DeadOrAlive", maxtime=40, t_load=10, t_sneeze=20, t_shoot=35),
    "FallingObjectWithAntiTrajectory5": _inst(
        "FallingObjectWithAntiTrajectory", TRAJ, maxtime=5, h0=3, maxheight=3, maxoffset=3
    ),
    "FallingObjectWithAntiTrajectory15": _inst(
        "FallingObjectWithAntiTrajectory", TRAJ, maxtime=15, h0=10, maxheight=10, maxoffset=10
    ),
    "FallingObjectWithAntiTrajectory25": _inst(
        "FallingObjectWithAntiTrajectory", TRAJ, maxtime=25, h0=18, maxheight=18, maxoffset=18
    ),
    "FallingObjectWithAntiTrajectory40": _inst(
        "FallingObjectWithAntiTrajectory", TRAJ, maxtime=40, h0=35, maxheight=35, maxoffset=35
    ),
    "FallingObjectWithEvents5": _inst(
        "FallingObjectWithEvents",
        TRAJ,
        maxtime=5,
        t_drop=0,
        t_obs=0,
        h0=3,
        maxheight=3,
        maxoffset=3,
    ),
    "FallingObjectWithEvents20": _inst(
        "FallingObjectWithEvents",
        TRAJ,
        maxtime=20,
        t_drop=12,
        t_obs=12,
        h0=3,
        maxheight=12,
        maxoffset=12,
    ),
    "FallingObjectWithEvents25": _inst(
        "FallingObjectWithEvents",
        TRAJ,
        maxtime=25,
        t_drop=18,
        t_obs=18,
        h0=3,
        maxheight=18,
        maxoffset=18,
    ),
    "FallingObjectWithEvents40": _inst(
        "FallingObjectWithEvents",
        TRAJ,
        maxtime=40,
        t_drop=0,
        t_obs=0,
        h0=35,
        maxheight=35,
        maxoffset=35,
    ),
    "Happy2": _inst("Happy", maxtime=2, t_feed=1),
    "Happy40": _inst("Happy", maxtime=40, t_feed=25),
    "HotAirBalloon3": _inst("HotAirBalloon", TRAJ, maxtime=3, t_off=2, maxheight=2, maxoffset=2),
    "HotAirBalloon15": _inst("HotAirBalloon", TRAJ, maxtime=15, t_off=6, maxheight=6, maxoffset=6),
    "HotAirBalloon20": _inst("HotAirBalloon", TRAJ, maxtime=20, t_off=8, maxheight=8, maxoffset=8),
    "HotAirBalloon40": _inst(
        "HotAirBalloon", TRAJ, maxtime=40, t_off=20, maxheight=20, maxoffset=20
    ),
    "KitchenSink_M5": _inst(
        "KitchenSink", TRAJ, maxtime=5, t_tapon=0, h_overflow=3, maxheight=4, maxoffset=4
    ),
    "KitchenSink_M25": _inst(
        "KitchenSink", TRAJ, maxtime=25, t_tapon=5, h_overflow=15, maxheight=15, maxoffset=15
    ),
    "KitchenSink_M40": _inst(
        "KitchenSink", TRAJ, maxtime=40, t_tapon=10, h_overflow=25, maxheight=25, maxoffset=25
    ),
    "RussianTurkey4": _inst("RussianTurkey", maxtime=4, t_load=1, t_spin=2, t_shoot=3),
    "RussianTurkey40": _inst("RussianTurkey", maxtime=40, t_load=10, t_spin=20, t_shoot=30),
    "StolenCar2": _inst("StolenCar", maxtime=2, t_park=0, extra=0),
    "StolenCar40": _inst("StolenCar", maxtime=40, t_park=20, extra=1),
    "StuffyRoom2": _inst("StuffyRoom", maxtime=2, t_start=0, t_close2=1),
    "StuffyRoom40": _inst("StuffyRoom", maxtime=40, t_start=10, t_close2=20),
    "Supermarket12": _inst("Supermarket", maxtime=12, t_a=5, t_b=10),
    "Supermarket40": _inst("Supermarket", maxtime=40, t_a=15, t_b=35),
    "Telephone3": _inst("Telephone", maxtime=3, t_pickup1=0, t_dial=1, t_pickup2=2),
    "Telephone40": _inst("Telephone", maxtime=40, t_pickup1=0, t_dial=8, t_pickup2=32),
    "ThielscherCircuit1": _inst("ThielscherCircuit", CAUSAL, maxtime=1, t_close1=0),
    "ThielscherCircuit20": _inst("ThielscherCircuit", CAUSAL, maxtime=20, t_close1=12),
    "ThielscherCircuit40": _inst("ThielscherCircuit", CAUSAL, maxtime=40, t_close1=25),
    "Yale3": _inst("Yale", maxtime=3, t_load=0, t_sneeze=1, t_shoot=2),
    "Yale40": _inst("Yale", maxtime=40, t_load=10, t_sneeze=20, t_shoot=35),
}

# Instances small enough to enumerate all models (projected on holdsAt/happens).
SMALL = [
    "KitchenSink_M5",
    "Yale3",
    "CoinToss4",
    "DeadOrAlive3",
    "StolenCar2",
    "StuffyRoom2",
    "Telephone3",
    "ThielscherCircuit1",
    "HotAirBalloon3",
    "FallingObjectWithEvents5",
    "FallingObjectWithAntiTrajectory5",
    "Supermarket12",
    "ChessBoard2",
    "Happy2",
    "RussianTurkey4",
]


def lookup(problem_name: str, e_file: Path | str | None = None) -> tuple[str, dict[str, Any]]:
    """Return (instance key, spec) for a benchmark, keyed by the .e file stem first."""
    keys = []
    if e_file is not None:
        keys.append(Path(e_file).stem)
    keys.append(Path(problem_name).stem)
    for k in keys:
        if k in INSTANCES:
            return k, INSTANCES[k]
    raise KeyError(f"no clingo encoding mapped for {problem_name!r} / {e_file!s}")


def horizon(problem_name: str, e_file: Path | str | None = None) -> int:
    return int(lookup(problem_name, e_file)[1]["consts"]["maxtime"])


def _run_worker(req: dict[str, Any], timeout: float | None) -> dict[str, Any]:
    before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    proc = subprocess.Popen(
        [sys.executable, str(WORKER), json.dumps(req)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        out, err = proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.communicate()
        return {
            "satisfiable": None,
            "timeout": True,
            "seconds": float(timeout or 0),
            "peak_mb": None,
            "atoms": None,
            "rules": None,
        }
    if proc.returncode != 0:
        raise RuntimeError(f"clingo worker failed (rc={proc.returncode}):\n{err}")
    res = json.loads(out.strip().splitlines()[-1])
    # RUSAGE_CHILDREN is a max over all reaped children; it only tells us about
    # this child if it grew, so the child's own RUSAGE_SELF figure is primary.
    after = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    res["children_maxrss_mb"] = after / 1024.0 if after > before else None
    res["timeout"] = False
    return res


def _request(spec: dict[str, Any], **kw: Any) -> dict[str, Any]:
    return {
        "files": [str(CLINGO_DIR / f) for f in spec["files"]],
        "consts": spec["consts"],
        **kw,
    }


def run_clingo(
    problem_name: str,
    e_file: Path | str | None = None,
    *,
    timeout: float | None = 600.0,
    show_model: bool = False,
) -> dict[str, Any]:
    """Ground and solve one benchmark up to its first model, in a child process.

    Returns {"satisfiable", "seconds", "peak_mb", "atoms", "rules", plus
    "ground_seconds", "solve_seconds", "base_mb", "maxtime", "instance",
    "timeout", and "model" (shown atoms) if show_model}.
    """
    key, spec = lookup(problem_name, e_file)
    res = _run_worker(_request(spec, mode="first", show_model=show_model), timeout)
    res["instance"] = key
    res["maxtime"] = spec["consts"]["maxtime"]
    return res


def count_models(
    problem_name: str,
    e_file: Path | str | None = None,
    *,
    max_models: int = 0,
    timeout: float | None = 600.0,
    all_models: bool = False,
) -> dict[str, Any]:
    """Enumerate models projected on the shown atoms (holdsAt/2, happens/2).

    ``max_models=0`` means all; result["exhausted"] tells whether the count is complete.
    With all_models, result["all_models"] lists each model's shown atoms.
    """
    key, spec = lookup(problem_name, e_file)
    res = _run_worker(
        _request(spec, mode="count", max_models=max_models, all_models=all_models), timeout
    )
    res["instance"] = key
    res["maxtime"] = spec["consts"]["maxtime"]
    return res


if __name__ == "__main__":  # tiny CLI: python benchmarks/clingo_runner.py Yale3 [--model]
    for name in sys.argv[1:]:
        if name.startswith("--"):
            continue
        print(json.dumps(run_clingo(name, show_model="--model" in sys.argv), indent=1))
    os._exit(0)
