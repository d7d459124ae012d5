"""Deep paths: a loop performing one action per iteration, verified at several depths.

The plan alternates `left` and `right` in the vacuum world (`examples/vacuum/
vacuum_plan.e`, property NoCleanWhenClean) for N timepoints: one path, one
timepoint per iteration. Replaying a path and committing a timepoint should cost
amortised O(1), so the time per timepoint should stay flat as N grows (it grew
linearly before: 2.6 s at depth 100, 31 s at 400).

    python benchmarks/deep_path.py [--depths 100,200,500,1000] [--json]

Each depth runs in this process on a fresh verifier; seconds are wall time of
`PlanVerifier.run()` (plan and environment loading excluded).
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))

from seecer.dec.reasoner import load_domain  # noqa: E402
from seecer.verify.binding import Binding  # noqa: E402
from seecer.verify.plan import PlanOptions, PlanVerifier, load_plan  # noqa: E402

ENV = ROOT / "examples" / "vacuum" / "vacuum_plan.e"


def loop_plan(timepoints: int) -> str:
    """A plan of `timepoints` performs (left, right, left, ...; an even number)."""
    return (
        "(defun main ()\n"
        f"  (dotimes (i {timepoints // 2})\n"
        "    (exe:perform (desig:an action (type left)))\n"
        "    (exe:perform (desig:an action (type right)))))\n"
    )


def run(depth: int, workdir: Path) -> dict:
    plan = workdir / f"loop{depth}.lisp"
    plan.write_text(loop_plan(depth))
    program = load_plan(str(plan))
    dom = load_domain(str(ENV))
    options = PlanOptions(only=["NoCleanWhenClean"], max_depth=max(1000, depth))
    verifier = PlanVerifier(program, dom, Binding(), options)
    start = time.perf_counter()
    result = verifier.run()
    seconds = time.perf_counter() - start
    return {
        "depth": depth,
        "verdict": result.verdict.label,
        "paths": result.paths,
        "solver_calls": result.solver_calls,
        "seconds": round(seconds, 3),
        "ms_per_timepoint": round(1000 * seconds / depth, 2),
        "grounding_s": round(result.ground_seconds, 3),
        "solving_s": round(result.solve_seconds, 3),
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--depths", default="100,200,500,1000")
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args(argv)
    depths = [int(d) for d in args.depths.split(",")]
    with tempfile.TemporaryDirectory() as tmp:
        rows = [run(d, Path(tmp)) for d in depths]
    if args.json:
        print(json.dumps(rows, indent=2))
        return 0
    print("deep path: one perform per loop iteration (vacuum world, NoCleanWhenClean)")
    print()
    print(
        "| depth | verdict | solver calls | total s | ms per timepoint | grounding s | solving s |"
    )
    print(
        "|------:|---------|-------------:|--------:|-----------------:|------------:|----------:|"
    )
    for r in rows:
        print(
            f"| {r['depth']:5d} | {r['verdict']:7s} | {r['solver_calls']:12d} | "
            f"{r['seconds']:7.2f} | {r['ms_per_timepoint']:16.2f} | "
            f"{r['grounding_s']:11.2f} | {r['solving_s']:9.2f} |"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
