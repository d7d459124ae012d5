"""Child-process worker for benchmarks.clingo_runner (run as a script).

argv[1] is a JSON object: {"files": [...], "consts": {name: value},
"mode": "first" | "count", "max_models": int, "show_model": bool}.
Prints one JSON object on stdout.
"""

from __future__ import annotations

import json
import resource
import sys
import time


def main() -> None:
    req = json.loads(sys.argv[1])
    import clingo

    base_kb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    args = ["--warn=none"]
    for k, v in req.get("consts", {}).items():
        args += ["-c", f"{k}={v}"]
    mode = req.get("mode", "first")
    if mode == "count":
        args += [f"--models={int(req.get('max_models', 0))}", "--project=show"]
    else:
        args += ["--models=1"]
    t0 = time.perf_counter()
    ctl = clingo.Control(args)
    for f in req["files"]:
        ctl.load(f)
    ctl.ground([("base", [])])
    t1 = time.perf_counter()
    count = 0
    first: list[str] | None = None
    models: list[list[str]] = []

    def on_model(m: clingo.Model) -> None:
        nonlocal count, first
        count += 1
        if first is None and req.get("show_model"):
            first = sorted(str(s) for s in m.symbols(shown=True))
        if req.get("all_models"):
            models.append(sorted(str(s) for s in m.symbols(shown=True)))

    res = ctl.solve(on_model=on_model)
    t2 = time.perf_counter()
    stats = ctl.statistics
    lp = stats.get("problem", {}).get("lp", {})
    out = {
        "satisfiable": bool(res.satisfiable),
        "exhausted": bool(res.exhausted),
        "ground_seconds": t1 - t0,
        "solve_seconds": t2 - t1,
        "seconds": t2 - t0,
        "peak_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0,
        "base_mb": base_kb / 1024.0,
        "atoms": int(lp.get("atoms", 0)),
        "rules": int(lp.get("rules", 0)),
        "models": count,
    }
    if first is not None:
        out["model"] = first
    if req.get("all_models"):
        out["all_models"] = models
    print(json.dumps(out))


if __name__ == "__main__":
    main()
