"""KitchenSink horizon sweep: seecer vs clingo at horizons 25, 40, 80, 160.

    python benchmarks/kitchensink_sweep.py [--horizons 25,40,80,160] [--timeout S]
                                           [--rule slack|proportional] [--json]

The variants are generated in a temporary directory from
benchmarks-ecasp/KitchenSink_M40.e.  The published files differ only in five
numbers (time horizon N, tap-on time, overflow height, and the height and offset
ranges):

    file   range time  Happens(TapOn(),t)  overflow height  range height  range offset
    M5     0 5         0                   3                0 4           1 4
    M25    0 25        5                   15               0 15          1 15
    M40    0 40        10                  25               0 25          1 25

The water rises one unit per step after the tap opens, overflows at the top of
the height range, and M25/M40 both leave exactly 5 timepoints after the overflow.
Scaling rule used here (``--rule slack``, the default) reproduces M25 and M40
exactly (M5 is a hand-made special case):

    t_tapon = 5 * floor(N / 20)
    H       = N - t_tapon - 5          (overflow height = max height = max offset)

so N = 25, 40, 80, 160 give (t_tapon, H) = (5, 15), (10, 25), (20, 55), (40, 115).
``--rule proportional`` instead scales M40 by N/40 (t_tapon = N/4, H = 5N/8,
rounded): (6, 16), (10, 25), (20, 50), (40, 100).  In the .e file the rule
rewrites ``range time 0 N``, ``range height 0 H``, ``range offset 1 H``,
``HoldsAt(Height(H),time) & HoldsAt(Filling(),time) -> Happens(Overflow(),time)``
and ``Happens(TapOn(),t_tapon)``; clingo gets the same numbers as constants
(maxtime, t_tapon, h_overflow, maxheight, maxoffset) for benchmarks/clingo/KitchenSink.lp.

Because H grows with N, the domain itself grows (the Trajectory axiom ranges
over height x offset x time), so the size columns are not expected to be linear
in N; the "x per doubling" columns show how seecer's CNF actually grows:
(size(N2)/size(N1)) ** (1 / log2(N2/N1)), i.e. 2.0 = linear, 4.0 = quadratic,
8.0 = cubic.
"""

from __future__ import annotations

import argparse
import json
import math
import re
import sys
import tempfile
from pathlib import Path
from typing import Any

if __package__ in (None, ""):
    sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from benchmarks.clingo_runner import INSTANCES, _request, _run_worker  # noqa: E402
from benchmarks.dec_vs_clingo import (  # noqa: E402
    DEC_ROOT,
    ECASP,
    compare_one,
    machine_line,
    print_table,
)

SOURCE = "KitchenSink_M40.e"


def params(n: int, rule: str = "slack") -> tuple[int, int]:
    """(t_tapon, H) for horizon n."""
    if rule == "proportional":
        return round(n / 4), round(5 * n / 8)
    tapon = 5 * (n // 20)
    return tapon, n - tapon - 5


def variant_text(src: str, n: int, tapon: int, h: int) -> str:
    subs = [
        (r"range time 0 \d+", f"range time 0 {n}"),
        (r"range height 0 \d+", f"range height 0 {h}"),
        (r"range offset 1 \d+", f"range offset 1 {h}"),
        (
            r"HoldsAt\(Height\(\d+\),time\) & HoldsAt\(Filling\(\),time\)",
            f"HoldsAt(Height({h}),time) & HoldsAt(Filling(),time)",
        ),
        (r"Happens\(TapOn\(\),\d+\)", f"Happens(TapOn(),{tapon})"),
    ]
    for pat, rep in subs:
        src, k = re.subn(pat, lambda _m, rep=rep: rep, src)
        if k != 1:
            raise ValueError(f"{SOURCE}: expected one match of {pat!r}, found {k}")
    return src


def sweep(
    horizons: list[int], timeout: float | None, rule: str = "slack", progress: bool = False
) -> list[dict[str, Any]]:
    src = (ECASP / SOURCE).read_text()
    files = INSTANCES["KitchenSink_M40"]["files"]
    rows: list[dict[str, Any]] = []
    with tempfile.TemporaryDirectory(prefix="kitchensink_") as tmp:
        for n in horizons:
            tapon, h = params(n, rule)
            path = Path(tmp) / f"KitchenSink_N{n}.e"
            path.write_text(variant_text(src, n, tapon, h))
            consts = {
                "maxtime": n,
                "t_tapon": tapon,
                "h_overflow": h,
                "maxheight": h,
                "maxoffset": h,
            }

            def clingo_fn(to, consts=consts, n=n):
                res = _run_worker(_request({"files": files, "consts": consts}, mode="first"), to)
                res["maxtime"] = n
                return res

            if progress:
                print(f"horizon {n} (t_tapon={tapon}, H={h})", file=sys.stderr, flush=True)
            row = compare_one(
                f"KitchenSink N={n}", path, timeout, include=[str(DEC_ROOT)], clingo_fn=clingo_fn
            )
            row.update({"horizon": n, "t_tapon": tapon, "height": h})
            rows.append(row)
    for prev, cur in zip(rows, rows[1:], strict=False):
        e = 1.0 / math.log2(cur["horizon"] / prev["horizon"])
        for key in ("variables", "clauses"):
            if prev[key] and cur[key]:
                cur[f"{key}_x"] = (cur[key] / prev[key]) ** e
    return rows


COLUMNS = [
    ("horizon", "horizon", ""),
    ("height", "H", ""),
    ("seecer_s", "seecer s", "s"),
    ("clingo_s", "clingo s", "s"),
    ("ratio", "ratio s/c", "ratio"),
    ("seecer_mb", "seecer MB", "mb"),
    ("clingo_mb", "clingo MB", "mb"),
    ("variables", "variables", ""),
    ("clauses", "clauses", ""),
    ("variables_x", "vars x/doubling", "ratio"),
    ("clauses_x", "clauses x/doubling", "ratio"),
    ("clingo_atoms", "clingo atoms", ""),
    ("clingo_rules", "clingo rules", ""),
    ("agree", "agree", "agree"),
]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--horizons", default="25,40,80,160")
    ap.add_argument("--timeout", type=float, default=600.0, help="seconds per run (default 600)")
    ap.add_argument("--rule", choices=("slack", "proportional"), default="slack")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)
    horizons = [int(x) for x in args.horizons.split(",") if x]
    if not args.json:
        print(machine_line(), flush=True)
    rows = sweep(horizons, args.timeout, args.rule, progress=not args.json and sys.stderr.isatty())
    if args.json:
        print(json.dumps(rows, indent=1))
    else:
        print_table(
            f"KitchenSink horizon sweep (rule {args.rule}: t_tapon, H = overflow height "
            "= max height = max offset), first model",
            COLUMNS,
            rows,
        )
        for r in rows:
            if r["seecer_s"] is not None and r["seecer_encode_s"] is not None:
                print(
                    f"N={r['horizon']}: seecer load {r['seecer_load_s']:.2f} s, "
                    f"ground+CNF {r['seecer_encode_s']:.2f} s, SAT {r['seecer_solve_s']:.2f} s;"
                    f" clingo ground {fmt_s(r.get('clingo_ground_s'))} s, "
                    f"solve {fmt_s(r.get('clingo_solve_s'))} s"
                )
    bad = [r["problem"] for r in rows if r["agree"] is False]
    if bad:
        print(f"DISAGREE on satisfiability: {', '.join(bad)}", file=sys.stderr)
        return 1
    return 0


def fmt_s(v: float | None) -> str:
    return "-" if v is None else f"{v:.2f}"


if __name__ == "__main__":
    sys.exit(main())
