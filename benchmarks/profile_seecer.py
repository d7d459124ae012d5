"""cProfile seecer on benchmark problems (one child process per problem).

    python benchmarks/profile_seecer.py [--top N] [--sort tottime|cumtime] NAME_OR_FILE...

NAME is a benchmarks-ecasp stem (e.g. FallingObjectWithAntiTrajectory40) or a
path to a .e file.  Prints the load / ground+CNF / SAT split measured by the
worker (with profiling overhead) and the top functions by tottime, and a
per-module tottime summary (which files the time is spent in).
"""

from __future__ import annotations

import argparse
import collections
import pstats
import sys
import tempfile
from pathlib import Path

if __package__ in (None, ""):
    sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from benchmarks.dec_vs_clingo import ECASP, run_seecer  # noqa: E402


def profile(target: str, top: int = 25, sort: str = "tottime", timeout: float = 1200) -> None:
    path = Path(target) if target.endswith(".e") else ECASP / f"{target}.e"
    with tempfile.TemporaryDirectory() as tmp:
        dump = str(Path(tmp) / "prof.out")
        r = run_seecer(path, timeout, profile=dump)
        print(
            f"== {path.stem}: {r['seconds']:.2f} s under cProfile (load {r['load_seconds']:.2f},"
            f" ground+CNF {r['encode_seconds']:.2f}, SAT {r['solve_seconds']:.2f}); "
            f"{r['variables']} vars, {r['clauses']} clauses, peak {r['peak_mb']:.0f} MB"
        )
        st = pstats.Stats(dump)
        by_module: collections.Counter[str] = collections.Counter()
        for (file, _line, _fn), (_cc, _nc, tt, _ct, _callers) in st.stats.items():  # type: ignore[attr-defined]
            key = file.split("/src/")[-1] if "/src/" in file else Path(file).name
            by_module[key] += tt
        total = sum(by_module.values())
        print("tottime by file:")
        for k, v in by_module.most_common(10):
            print(f"  {v:7.2f} s {100 * v / total:5.1f}%  {k}")
        st.strip_dirs().sort_stats(sort).print_stats(top)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("targets", nargs="+")
    ap.add_argument("--top", type=int, default=25)
    ap.add_argument("--sort", default="tottime")
    args = ap.parse_args(argv)
    for t in args.targets:
        profile(t, args.top, args.sort)
    return 0


if __name__ == "__main__":
    sys.exit(main())
