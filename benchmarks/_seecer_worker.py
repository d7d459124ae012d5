"""Child-process worker for benchmarks/dec_vs_clingo.py (run as a script).

argv[1] is a JSON object: {"file": path to the .e file, "include": [dirs],
"max_models": int (default 1), "profile": optional path for a cProfile dump}.
Prints one JSON object on stdout (last line).

``seconds`` is the wall time of load_domain (parse + check) + run(domain, 1)
(ground + CNF + SAT up to the first model), measured here, in the child, after
the seecer modules are imported, i.e. interpreter start-up and imports are
excluded exactly as benchmarks/_clingo_worker.py excludes ``import clingo``.
``peak_mb`` is ru_maxrss of this process (the whole process, like clingo's);
``base_mb`` is ru_maxrss just before the timed region.
"""

from __future__ import annotations

import json
import resource
import sys
import time


def main() -> None:
    req = json.loads(sys.argv[1])
    from seecer.dec.reasoner import load_domain, run

    base_kb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    prof = None
    if req.get("profile"):
        import cProfile

        prof = cProfile.Profile()
        prof.enable()
    t0 = time.perf_counter()
    dom = load_domain(req["file"], req.get("include", []))
    t1 = time.perf_counter()
    # explain=False: time to the first model; an UNSAT core is not part of that.
    res = run(dom, int(req.get("max_models", 1)), explain=False)
    t2 = time.perf_counter()
    if prof is not None:
        prof.disable()
        prof.dump_stats(req["profile"])
    enc = res.encoding
    out = {
        "satisfiable": res.count > 0,
        "models": res.count,
        "seconds": t2 - t0,
        "load_seconds": t1 - t0,
        "encode_seconds": res.encode_seconds,
        "solve_seconds": res.solve_seconds,
        "peak_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0,
        "base_mb": base_kb / 1024.0,
        "variables": enc.num_vars,
        "clauses": len(enc.clauses),
        "horizon": enc.grounder.tmax,
    }
    print(json.dumps(out), flush=True)


if __name__ == "__main__":
    main()
