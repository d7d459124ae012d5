"""Self-check of the clingo encodings of the ECASP benchmarks.

    python benchmarks/check_clingo.py [--no-count] [NAME ...]

Runs every mapped benchmark to its first model, prints problem, horizon,
satisfiable, seconds (ground+solve), peak MB, atoms, rules; for the small
instances it also enumerates all models projected on holdsAt/happens and, where
the benchmark equals an example of the DEC reasoner distribution, compares the
models with the DEC reasoner's recorded output (examples/**/*.txt).
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

if __package__ in (None, ""):
    sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from benchmarks.clingo_runner import INSTANCES, SMALL, count_models, run_clingo  # noqa: E402

DEC_ROOT = Path("/work/shared/dec-reasoner")
ECASP = DEC_ROOT / "benchmarks-ecasp"
EXAMPLES = DEC_ROOT / "examples"

# benchmark instance -> DEC reasoner example output with identical axioms
EXAMPLE_OUTPUT = {
    "Yale3": "Shanahan1997/Yale.txt",
    "DeadOrAlive3": "Shanahan1997/DeadOrAlive.txt",
    "StolenCar2": "Shanahan1997/StolenCar.txt",
    "StuffyRoom2": "Shanahan1997/StuffyRoom.txt",
    "Supermarket12": "Shanahan1997/Supermarket.txt",
    "ChessBoard2": "Shanahan1999/ChessBoard.txt",
    "CoinToss4": "Shanahan1999/CoinToss.txt",
    "Happy2": "Shanahan1999/Happy.txt",
    "RussianTurkey4": "Shanahan1999/RussianTurkey.txt",
    "ThielscherCircuit1": "Shanahan1999/ThielscherCircuit.txt",
    "FallingObjectWithAntiTrajectory5": "Mueller2006/Chapter7/FallingObjectWithAntiTrajectory.txt",
    "FallingObjectWithEvents5": "Mueller2006/Chapter7/FallingObjectWithEvents.txt",
    "HotAirBalloon3": "Mueller2006/Chapter7/HotAirBalloon.txt",
    "Telephone3": "Mueller2006/Chapter3/Telephone1.txt",
}


def _asp_term(t: str) -> str:
    """DEC term text -> clingo term text: Drop(Nathan, Apple) -> drop(nathan,apple)."""
    t = t.replace(" ", "").replace("()", "")
    return re.sub(r"\b([A-Z])", lambda m: m.group(1).lower(), t)


def parse_dec_output(path: Path, maxtime: int) -> tuple[int, list[frozenset[str]]]:
    """Parse a DEC reasoner .txt (timediff on) into (reported count, holdsAt/happens models)."""
    text = path.read_text()
    m = re.search(r"^(\d+) models?$", text, re.M)
    reported = int(m.group(1)) if m else 0
    models: list[frozenset[str]] = []
    for block in re.split(r"^---$", text, flags=re.M)[1:]:
        models.append(frozenset(_parse_model(block.split("\nP\n")[0], maxtime)))
    return reported, models


def _parse_model(body: str, maxtime: int) -> set[str]:
    true: set[str] = set()
    atoms: set[str] = set()
    state_at: dict[int, set[str]] = {}
    t: int | None = None
    pending: list[tuple[str, str]] = []

    def close(tp: int | None) -> None:
        if tp is None:
            return
        for sign, f in pending:
            (true.add if sign == "+" else true.discard)(f)
        pending.clear()
        state_at[tp] = set(true)

    for ln in body.splitlines():
        ln = ln.strip()
        if not ln or ln.startswith("model"):
            continue
        if ln.isdigit():
            close(t)
            t = int(ln)
            continue
        if re.match(r"^\w+:", ln) or ln.startswith("encoding"):
            break
        ln = ln.rstrip(".")
        if ln.startswith("Happens("):
            ev, tp = ln[len("Happens(") : -1].rsplit(",", 1)
            atoms.add(f"happens({_asp_term(ev)},{int(tp)})")
        elif ln[0] in "+-":
            pending.append((ln[0], _asp_term(ln[1:])))
        else:
            pending.append(("+", _asp_term(ln)))
    close(t)
    cur: set[str] = set()
    for k in range(maxtime + 1):  # timediff output: unchanged timepoints carry over
        cur = state_at.get(k, cur)
        atoms.update(f"holdsAt({f},{k})" for f in cur)
    return atoms


def main(argv: list[str]) -> int:
    do_count = "--no-count" not in argv
    names = [a for a in argv if not a.startswith("--")] or list(INSTANCES)
    rows = []
    problems = []
    for name in names:
        e_file = ECASP / f"{name}.e"
        r = run_clingo(name, e_file)
        row = {
            "problem": name,
            "horizon": r["maxtime"],
            "sat": r["satisfiable"],
            "seconds": r["seconds"],
            "mb": r["peak_mb"],
            "atoms": r["atoms"],
            "rules": r["rules"],
            "models": "",
            "dec": "",
        }
        if not r["satisfiable"]:
            problems.append(f"{name}: UNSATISFIABLE")
        if do_count and name in SMALL:
            c = count_models(name, e_file, all_models=True)
            row["models"] = str(c["models"]) + ("" if c["exhausted"] else "+")
            ex = EXAMPLE_OUTPUT.get(name)
            if ex:
                reported, dec_models = parse_dec_output(EXAMPLES / ex, r["maxtime"])
                ours = {frozenset(m) for m in c["all_models"]}
                same = ours == set(dec_models)
                row["dec"] = f"{reported} {'same' if same else 'DIFF'}"
                if not same or reported != c["models"]:
                    problems.append(
                        f"{name}: clingo {c['models']} models, DEC {reported}; sets equal: {same}"
                    )
                    for m in set(dec_models) - ours:
                        problems.append(f"  only DEC:    {sorted(m)}")
                    for m in ours - set(dec_models):
                        problems.append(f"  only clingo: {sorted(m)}")
        rows.append(row)
    _print(rows)
    for p in problems:
        print(p)
    print("all OK" if not problems else f"{len(problems)} problem line(s)")
    return 1 if problems else 0


def _print(rows: list[dict]) -> None:
    cols = [
        ("problem", "Problem"),
        ("horizon", "maxtime"),
        ("sat", "SAT"),
        ("seconds", "seconds"),
        ("mb", "peak MB"),
        ("atoms", "atoms"),
        ("rules", "rules"),
        ("models", "#models"),
        ("dec", "DEC #models / set"),
    ]

    def fmt(k: str, v) -> str:
        if k == "seconds":
            return f"{v:.3f}"
        if k == "mb":
            return f"{v:.1f}"
        return str(v)

    try:
        from rich.console import Console
        from rich.table import Table

        tab = Table(title="clingo on ECASP benchmarks (ground+solve to first model)")
        for k, h in cols:
            tab.add_column(h, justify="left" if k in ("problem", "dec") else "right")
        for r in rows:
            tab.add_row(*(fmt(k, r[k]) for k, _ in cols))
        Console(width=140).print(tab)
    except ImportError:  # plain text
        print("\t".join(h for _, h in cols))
        for r in rows:
            print("\t".join(fmt(k, r[k]) for k, _ in cols))


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
