"""The paper's Table 1 beside seecer's: the six supermarket plans, verified.

    python benchmarks/table1.py [--json] [--only NAME]... [--sweep] [--timeout S] [--jobs N]
    python benchmarks/table1.py --sweep-only [--max-objects N] [--json] [--timeout S]
    python benchmarks/table1.py --against REV [--repeat K] [--only NAME]...

For each plan: lines of the plan, verdict, paths, total time, time grounding /
encoding, solver time, and the paper's figures (DEC-SEECER, 2022) next to them
with the speed-up. `--sweep` adds the scaling sweep: Shopping Demo with 2..10
objects and Shelf Filling with 3..6 (examples/supermarket/scaling/, written by
its make.py); `--sweep-only` runs just the sweep, `--max-objects N` leaves out
its instances with more than N objects. `--jobs N` searches each plan with N
worker processes (`seecer verify --jobs`).
`--against REV` measures this tree and git revision REV (e.g. `HEAD~1`, checked
out in a temporary worktree) side by side in one run: each plan in a fresh
process per tree, the trees alternating, K times each; the best time of each
is printed with both verdicts and path counts (a refactoring must not change
them, and should not slow down beyond noise).
Verdicts come from the environment and the plans only: each run is a plain
`verify_plan` call; the expected column is printed for comparison, not used.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SUPER = ROOT / "examples" / "supermarket"
sys.path.insert(0, str(ROOT / "src"))
sys.path.insert(0, str(ROOT))

from benchmarks.machine import cpu_name  # noqa: E402
from seecer.dec.reasoner import load_domain  # noqa: E402
from seecer.symex.engine import merge_count  # noqa: E402
from seecer.verify.binding import Binding  # noqa: E402
from seecer.verify.plan import PlanOptions, PlanVerifier, load_plan  # noqa: E402


@dataclass(frozen=True)
class Row:
    plan: str
    file: str
    env: str
    paper_loc: int
    paper_verdict: str
    paper_paths: int
    paper_seconds: float


ROWS = [
    Row("Shopping Demo", "shopping_demo.lisp", "shopping.e", 338, "safe", 16, 2144),
    Row("Modified Shopping Demo 1", "shopping_demo_mod1.lisp", "shopping.e", 338, "unsafe", 2, 343),
    Row("Modified Shopping Demo 2", "shopping_demo_mod2.lisp", "shopping.e", 327, "unsafe", 1, 176),
    Row("Shelf Filling", "shelf_filling.lisp", "shelf_filling.e", 914, "safe", 123, 31370),
    Row(
        "Modified Shelf Filling 1",
        "shelf_filling_mod1.lisp",
        "shelf_filling.e",
        823,
        "unsafe",
        10,
        2823,
    ),
    Row(
        "Modified Shelf Filling 2",
        "shelf_filling_mod2.lisp",
        "shelf_filling.e",
        911,
        "unsafe",
        11,
        3326,
    ),
]


# The scaling sweep (examples/supermarket/scaling/make.py writes these): plan,
# scenario, number of objects.
SWEEP = [(f"shopping_demo_{n}.lisp", f"shopping_{n}.e", n) for n in range(2, 11)]
SWEEP += [(f"shelf_filling_{n}.lisp", f"shelf_filling_{n}.e", n) for n in range(3, 7)]


def sweep_cases(max_objects: int | None) -> list[tuple[str, str, int]]:
    """The sweep's instances, without those of more than `max_objects` objects."""
    return [c for c in SWEEP if max_objects is None or c[2] <= max_objects]


def lines_of(path: Path) -> int:
    """Non-blank, non-comment lines."""
    return sum(
        1
        for line in path.read_text().splitlines()
        if line.strip() and not line.strip().startswith(";")
    )


def verify(plan: Path, env: Path, binding: Path, timeout: float | None, jobs: int = 1) -> dict:
    start = time.perf_counter()
    program = load_plan(str(plan))
    dom = load_domain(str(env))
    options = PlanOptions(timeout=timeout, jobs=jobs, first=True)  # the paper: --first
    verifier = PlanVerifier(program, dom, Binding.load(str(binding)), options)
    result = verifier.run()
    total = time.perf_counter() - start
    failing = sorted(
        {v.property for cx in result.counterexamples for v in cx.counterexample.violations}
    )
    return {
        "verdict": result.verdict.label,
        "paths": result.paths,
        "time_s": round(total, 3),
        "grounding_s": round(result.ground_seconds, 3),
        "solving_s": round(result.solve_seconds, 3),
        "solver_calls": result.solver_calls,
        # branches merged instead of split (in this process: not a worker's, --jobs)
        "merges": merge_count(verifier._native_cache),
        "failing": failing,
        "reasons": result.reasons,
    }


def table(rows: list[dict], headers: list[str]) -> str:
    widths = [max(len(h), *(len(str(r[h])) for r in rows)) for h in headers]
    out = ["| " + " | ".join(h.ljust(w) for h, w in zip(headers, widths, strict=True)) + " |"]
    out.append("|" + "|".join("-" * (w + 2) for w in widths) + "|")
    for r in rows:
        cells = [
            str(r[h]).rjust(w) if isinstance(r[h], (int, float)) else str(r[h]).ljust(w)
            for h, w in zip(headers, widths, strict=True)
        ]
        out.append("| " + " | ".join(cells) + " |")
    return "\n".join(out)


def machine() -> str:
    import os

    return f"{cpu_name()}, {os.cpu_count()} cores, Python {platform.python_version()}"


def _run_tree(tree: Path, plan_file: str, timeout: float | None) -> dict:
    """One plan of Table 1 measured by `tree`'s own benchmark, in a fresh process."""
    cmd = [sys.executable, str(tree / "benchmarks" / "table1.py"), "--json", "--only", plan_file]
    if timeout is not None:
        cmd += ["--timeout", str(timeout)]
    env = dict(os.environ, PYTHONPATH=str(tree / "src"))
    out = subprocess.run(cmd, cwd=tree, env=env, capture_output=True, text=True, check=True)
    return json.loads(out.stdout)[0]


def compare(rev: str, repeat: int, only: list[str], timeout: float | None) -> int:
    """This tree beside revision `rev`, plan by plan (see the module docstring)."""
    with tempfile.TemporaryDirectory() as tmp:
        other = Path(tmp) / "rev"
        subprocess.run(
            ["git", "-C", str(ROOT), "worktree", "add", "--detach", str(other), rev],
            check=True,
            capture_output=True,
        )
        try:
            rows = []
            for row in ROWS:
                if only and not any(o in row.file for o in only):
                    continue
                now, then = [], []
                for _ in range(repeat):
                    now.append(_run_tree(ROOT, row.file, timeout))
                    then.append(_run_tree(other, row.file, timeout))
                best_now = min(r["time_s"] for r in now)
                best_then = min(r["time_s"] for r in then)
                rows.append(
                    {
                        "plan": row.plan,
                        "verdict": now[0]["verdict"],
                        f"verdict {rev}": then[0]["verdict"],
                        "paths": now[0]["paths"],
                        f"paths {rev}": then[0]["paths"],
                        "time_s": best_now,
                        f"time_s {rev}": best_then,
                        "ratio": round(best_now / max(best_then, 1e-9), 2),
                    }
                )
                print(f"done: {row.plan}", file=sys.stderr)
        finally:
            subprocess.run(
                ["git", "-C", str(ROOT), "worktree", "remove", "--force", str(other)],
                check=False,
                capture_output=True,
            )
    print(f"machine: {machine()}; best of {repeat} per tree, trees alternating")
    print(f"this tree beside {rev} (ratio = time now / time at {rev})\n")
    print(table(rows, list(rows[0]) if rows else ["plan"]))
    same = all(
        r["verdict"] == r[f"verdict {rev}"] and r["paths"] == r[f"paths {rev}"] for r in rows
    )
    print("\nverdicts and paths: " + ("the same" if same else "DIFFERENT"))
    return 0 if same else 1


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--only", action="append", default=[], help="substring of a plan file")
    ap.add_argument("--sweep", action="store_true", help="also the scaling sweep")
    ap.add_argument(
        "--sweep-only", action="store_true", help="only the scaling sweep, not the six plans"
    )
    ap.add_argument(
        "--max-objects",
        type=int,
        default=None,
        metavar="N",
        help="leave out sweep instances with more than N objects",
    )
    ap.add_argument("--timeout", type=float, default=None, help="seconds per plan")
    ap.add_argument("--jobs", type=int, default=1, help="worker processes per plan")
    ap.add_argument("--against", metavar="REV", help="measure beside git revision REV")
    ap.add_argument("--repeat", type=int, default=3, help="runs per tree with --against")
    args = ap.parse_args(argv)
    if args.against:
        return compare(args.against, max(1, args.repeat), args.only, args.timeout)
    binding = SUPER / "binding.toml"
    results = []
    for row in [] if args.sweep_only else ROWS:
        if args.only and not any(o in row.file for o in args.only):
            continue
        r = verify(SUPER / row.file, SUPER / row.env, binding, args.timeout, args.jobs)
        results.append(
            {
                "plan": row.plan,
                "jobs": args.jobs,
                "LOC": lines_of(SUPER / row.file),
                "verdict": r["verdict"],
                "paths": r["paths"],
                "time_s": r["time_s"],
                "grounding_s": r["grounding_s"],
                "solving_s": r["solving_s"],
                "solver_calls": r["solver_calls"],
                "merges": r["merges"],
                "failing": ", ".join(r["failing"]),
                "paper LOC": row.paper_loc,
                "paper verdict": row.paper_verdict,
                "paper paths": row.paper_paths,
                "paper s": row.paper_seconds,
                "speed-up": round(row.paper_seconds / max(r["time_s"], 1e-9), 1),
                "reasons": "; ".join(r["reasons"]),
            }
        )
        if not args.json:
            print(f"done: {row.plan}: {r['verdict']} in {r['time_s']} s", file=sys.stderr)
    sweep = []
    if args.sweep or args.sweep_only:
        scaling = SUPER / "scaling"
        for plan, env, n in sweep_cases(args.max_objects):
            r = verify(
                scaling / plan, scaling / env, scaling / "binding.toml", args.timeout, args.jobs
            )
            sweep.append(
                {
                    "plan": plan,
                    "objects": n,
                    "jobs": args.jobs,
                    **{k: r[k] for k in ("verdict", "paths", "time_s", "solver_calls", "merges")},
                }
            )
            if not args.json:
                print(f"done: {plan}: {r['verdict']} in {r['time_s']} s", file=sys.stderr)
    if args.json:
        print(json.dumps(results + [dict(r, sweep=True) for r in sweep], indent=2))
        return 0
    print(f"machine: {machine()}; --jobs {args.jobs}")
    if not args.sweep_only:
        print("Table 1: seecer beside DEC-SEECER (2022); paper times from the paper's machine\n")
    headers = [
        "plan",
        "LOC",
        "verdict",
        "paths",
        "merges",
        "time_s",
        "grounding_s",
        "solving_s",
        "paper LOC",
        "paper verdict",
        "paper paths",
        "paper s",
        "speed-up",
    ]
    if results:
        print(table(results, headers))
    for r in results:
        if r["failing"]:
            print(f"  {r['plan']}: fails {r['failing']}")
        if r["reasons"]:
            print(f"  {r['plan']}: unknown because {r['reasons']}")
    if sweep:
        print("\nScaling sweep\n")
        headers = ["plan", "objects", "verdict", "paths", "merges", "time_s", "solver_calls"]
        print(table(sweep, headers))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
