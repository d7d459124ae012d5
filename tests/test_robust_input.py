"""Regression tests for the input-robustness findings of issue 10 (fuzzing, section 6).

Each test is the minimal reproducer of one finding: bad flags, unreadable or
undecodable files, wrong binding values, deep nesting, huge numbers and huge
groundings must all end in exit 2 with a message that names the file (and line
and column where there is one), before anything runs; never a traceback, a
crash in C, or memory exhaustion. Most run `seecer.cli.main` in-process; the
broken-pipe test needs a real pipe and runs the command as a subprocess.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from seecer.cli import EXIT_BAD_INPUT, main

ROOT = Path(__file__).resolve().parents[1]
VACUUM = ROOT / "examples" / "vacuum"
VACUUM_E = str(VACUUM / "vacuum.e")
PLAN_E = str(VACUUM / "vacuum_plan.e")
PLAN = str(VACUUM / "vacuum.lisp")
MUTANT = str(VACUUM / "vacuum_mutant_no_second_clean.lisp")
SHOP_BINDING = ROOT / "examples" / "supermarket" / "binding.toml"


def run(capsys, *argv: str) -> tuple[int, str, str]:
    rc = main(list(argv))
    out, err = capsys.readouterr()
    assert "Traceback" not in err
    assert "internal error" not in err, err
    return rc, out, err


def bad(capsys, *argv: str) -> str:
    """Run a command that must be refused with exit 2; return its stderr."""
    rc, out, err = run(capsys, *argv)
    assert rc == EXIT_BAD_INPUT, (rc, out, err)
    return err.strip()


# ---------------------------------------------------------------- flags


VERIFY = ("verify", PLAN, "--env", PLAN_E)


@pytest.mark.parametrize(
    "argv",
    [
        ("dec", VACUUM_E, "--solver", "nosuchsolver"),
        ("sequence", VACUUM_E, "Left", "--solver", "nosuchsolver"),
        (*VERIFY, "--solver", "nosuchsolver"),
    ],
)
def test_unknown_solver_is_refused_in_every_command(capsys, argv):
    err = bad(capsys, *argv)
    assert err.startswith("seecer: error: --solver nosuchsolver: no such solver"), err
    assert "glucose4" in err  # the names it knows


def test_verify_refuses_lingeling_instead_of_aborting_in_c(capsys):
    # Lingeling aborted with SIGABRT ("lglassume: assuming melted literal").
    err = bad(capsys, *VERIFY, "--solver", "lingeling")
    assert "cannot solve incrementally under assumptions" in err


def test_dec_refuses_a_solver_that_cannot_enumerate(capsys):
    err = bad(capsys, "dec", VACUUM_E, "--solver", "kissat")
    assert "cannot take clauses after a solve" in err


def test_sequence_timeout_needs_an_interruptible_solver(capsys):
    err = bad(capsys, "sequence", VACUUM_E, "Left", "--solver", "cadical153", "--timeout", "5")
    assert "cannot be interrupted" in err


def test_a_solver_alias_is_accepted(capsys):
    rc, out, _err = run(capsys, *VERIFY, "--solver", "g4")
    assert rc == 0 and out.startswith("Safe")


@pytest.mark.parametrize(
    ("flag", "value"),
    [
        ("--max-steps", "-1"),
        ("--max-paths", "-1"),
        ("--max-depth", "-5"),
        ("--timeout", "-1"),
        ("--timeout", "nan"),
        ("--timeout", "inf"),
        ("--jobs", "-2"),
    ],
)
def test_negative_limits_are_refused_before_anything_runs(capsys, flag, value):
    # The plan does not even exist: the flag is refused before any file is read.
    err = bad(capsys, "verify", "/nonexistent.lisp", "--env", PLAN_E, flag, value)
    assert err.startswith(f"seecer: error: {flag} "), err


def test_negative_models_are_refused(capsys):
    err = bad(capsys, "dec", "/nonexistent.e", "--models", "-1")
    assert err.startswith("seecer: error: --models -1"), err


def test_too_many_jobs_are_capped_with_a_note(capsys):
    rc, out, err = run(capsys, *VERIFY, "--jobs", "1000")
    assert rc == 0 and out.startswith("Safe")
    assert "note: --jobs 1000 capped to" in err


def test_broken_pipe_keeps_the_verdict(tmp_path):
    """`seecer verify ... | head` must still exit 1 on Unsafe (it exited 0)."""
    env = {**os.environ, "PYTHONPATH": str(ROOT / "src")}
    proc = subprocess.Popen(
        [sys.executable, "-m", "seecer.cli", "verify", MUTANT, "--env", PLAN_E, "--json"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        env=env,
    )
    assert proc.stdout is not None and proc.stderr is not None
    proc.stdout.close()  # the reader is gone before the first byte is written
    err = proc.stderr.read().decode()
    assert proc.wait(timeout=120) == 1, err
    assert "Traceback" not in err and "BrokenPipe" not in err


# ---------------------------------------------------------------- source files


def test_invalid_utf8_in_e_is_located_at_the_byte(tmp_path, capsys):
    path = tmp_path / "latin1.e"
    path.write_bytes(b"sort thing\n; caf\xe9 au lait\n")
    err = bad(capsys, "dec", str(path))
    assert err.startswith(f"{path}:2:6: invalid UTF-8 (byte 0xe9)"), err


def test_invalid_utf8_in_a_loaded_e_names_both_places(tmp_path, capsys):
    # A valid two-byte é first: the column counts characters, not bytes.
    (tmp_path / "inc.e").write_bytes(b"sort thing\n; caf\xc3\xa9 \xff\n")
    main_e = tmp_path / "main.e"
    main_e.write_text("sort other\nload inc.e\n")
    err = bad(capsys, "dec", str(main_e))
    assert err.startswith(f"{main_e}:2:1: cannot load"), err
    assert "inc.e:2:8: invalid UTF-8 (byte 0xff)" in err


def test_invalid_utf8_in_the_plan_is_located(tmp_path, capsys):
    plan = tmp_path / "plan.lisp"
    plan.write_bytes(b"; caf\xe9\n(defun main () 1)\n")
    err = bad(capsys, "verify", str(plan), "--env", PLAN_E)
    assert err.startswith(f"{plan}:1:6: invalid UTF-8"), err


def test_invalid_utf8_in_the_binding_is_located(tmp_path, capsys):
    binding = tmp_path / "b.toml"
    binding.write_bytes(b"[poses]\n# caf\xe9\n")
    err = bad(capsys, *VERIFY, "--binding", str(binding))
    assert err.startswith(f"{binding}:2:6: invalid UTF-8"), err


@pytest.mark.parametrize("special", ["/dev/zero", "dir"])
def test_a_non_regular_main_file_is_refused_unread(tmp_path, capsys, special):
    path = str(tmp_path) if special == "dir" else special
    err = bad(capsys, "dec", path)
    assert "not a regular file" in err and path in err


def test_dev_zero_as_plan_or_binding_is_refused(capsys):
    assert "not a regular file" in bad(capsys, "verify", "/dev/zero", "--env", PLAN_E)
    assert "not a regular file" in bad(capsys, *VERIFY, "--binding", "/dev/zero")


def test_load_of_a_name_over_255_characters_is_located(tmp_path, capsys):
    path = tmp_path / "long.e"
    path.write_text("sort thing\nload " + "a" * 300 + ".e\n")
    err = bad(capsys, "dec", str(path))
    assert err.startswith(f"{path}:2:1: cannot load 'aaaa"), err
    assert "File name too long" in err


# ---------------------------------------------------------------- binding values


@pytest.mark.parametrize(
    ("toml", "where", "message"),
    [
        ('[poses]\nZp = ["a","b","c"]\n', "2:6: poses.Zp", "must be a number, not the string 'a'"),
        ("[poses]\nZp = [inf, nan, 1]\n", "2:6: poses.Zp", "must be a finite number, not inf"),
        ("[poses]\nZp = [1, nan, 1]\n", "2:6: poses.Zp", "must be a finite number, not nan"),
        ("[poses]\nZp = 1979-05-27\n", "2:6: poses.Zp", "a pose must be [x, y, z], not a date"),
        ("[poses]\nZp = [true, 1, 2]\n", "2:6: poses.Zp", "must be a number, not a boolean"),
        ("[poses]\nZp = [1, 2]\n", "2:6: poses.Zp", "not a list of 2"),
        (
            '[functions.y]\ndec = "Y"\nscale = "abc"\n',
            "3:9: functions.y.scale",
            "must be a number, not the string 'abc'",
        ),
        ("events = 5\n", "1:10: events", "must be a table, not the number 5"),
        ("constants = 5\n", "1:13: constants", "must be a table, not the number 5"),
        ("[constants]\nDetectionPose = 3\n", "2:17: constants.DetectionPose", "non-empty string"),
        ("[functions.y]\nscale = 0.01\n", "1:2: functions.y", 'needs `dec = "F"`'),
        ("[events.Going]\nargs = 5\n", "2:8: events.Going.args", "must be a list of strings"),
        (
            '[events.Going]\nargs = "target"\n',
            "2:8: events.Going.args",
            "must be a list of strings, not the string 'target'",
        ),
        ("[events.Going]\nargs = [1]\n", "2:8: events.Going.args", "not the number 1"),
        ('[events.Going]\narg = ["target"]\n', "2:7: events.Going.arg", "unknown key"),
        ("[pose]\nA = [1, 2, 3]\n", "1:2: pose", "unknown key in a binding"),
        ('[evnts.Going]\nargs = ["target"]\n', "1:2: evnts", "unknown key in a binding"),
        ("events.Going.args = 7\n", "1:21: events.Going.args", "must be a list of strings"),
        ("a = 1\na = 2\n", "2:6", "Cannot overwrite a value"),
        ("[poses]\nA = [1, 2\n", "3:1", "Unclosed array"),
        ("[poses]\nA = [1, 2, 3]\nB = ", "3:5", "Invalid value"),
    ],
)
def test_wrong_binding_values_are_located(tmp_path, capsys, toml, where, message):
    binding = tmp_path / "b.toml"
    binding.write_text(toml)
    err = bad(capsys, *VERIFY, "--binding", str(binding))
    assert err.startswith(f"{binding}:{where}: "), err
    assert message in err


def test_deep_toml_arrays_are_an_error(tmp_path, capsys):
    binding = tmp_path / "b.toml"
    binding.write_text("x = " + "[" * 100_000 + "]" * 100_000 + "\n")
    err = bad(capsys, *VERIFY, "--binding", str(binding))
    assert err == f"seecer: error: {binding}: arrays or tables nested too deeply"


def test_the_shipped_bindings_pass_the_schema():
    from seecer.verify.binding import Binding

    b = Binding.load(str(SHOP_BINDING))
    assert b.events == {
        "Going": ["target"],
        "MovingTorso": ["joint-angle"],
        "PickingUp": ["arm", "object"],
        "Placing": ["arm", "object", "target"],
    }
    assert b.ignored == {"PickingUp": ["grasp"]}
    assert len(b.poses) == 9 and b.functions["Y"].dec == "Y"
    assert str(b.functions["Z"].scale) == "1/100"


# ---------------------------------------------------------------- deep and huge `.e` text

PRELUDE = "sort thing\nfluent F\nrange time 0 1\nrange offset 1 1\n"  # formulas on line 5


def write_e(tmp_path: Path, body: str) -> Path:
    path = tmp_path / "t.e"
    path.write_text("load foundations/Root.e\nload foundations/EC.e\n" + PRELUDE + body)
    return path  # the body starts on line 7


@pytest.mark.parametrize(
    ("body", "col"),
    [
        ("(" * 100_000 + "HoldsAt(F,0)" + ")" * 100_000 + ".\n", 201),
        ("!" * 100_000 + "HoldsAt(F,0).\n", 201),
        ("HoldsAt(F," + "-" * 100_000 + "1).\n", 210),
        ("[time] " * 600 + "HoldsAt(F,time).\n", 7 * 200 + 1),
        ("!(" * 50_000 + "HoldsAt(F,0)" + ")" * 50_000 + ".\n", 201),
    ],
    ids=["parentheses", "not", "minus", "quantifiers", "not-parentheses"],
)
def test_deep_formulas_are_refused_at_the_limit(tmp_path, capsys, body, col):
    from seecer.dec.parser import MAX_NESTING

    path = write_e(tmp_path, body)
    err = bad(capsys, "dec", str(path))
    assert err.startswith(f"{path}:7:{col}: formula nested more than {MAX_NESTING} deep"), err


def test_nesting_at_the_limit_is_parsed_and_solved(tmp_path, capsys):
    from seecer.dec.parser import MAX_NESTING, parse_formula
    from seecer.dec.syntax import Not

    # Under the default recursion limit (the API, not the CLI's big-stack thread).
    n = MAX_NESTING
    formula = parse_formula("!" * n + "F")
    for _ in range(n):
        assert isinstance(formula, Not)
        formula = formula.operand
    # A long flat conjunction is not nesting.
    parse_formula(" & ".join(["F"] * 2 * MAX_NESTING))
    # 199 negations of HoldsAt(F,0) (its parentheses are the 200th level): F is
    # false at 0 in the only model.
    path = write_e(tmp_path, "!" * (MAX_NESTING - 1) + "HoldsAt(F,0).\n")
    rc, out, _err = run(capsys, "dec", str(path), "--json")
    assert rc == 0 and '"count": 1' in out and '"F()"' not in out


@pytest.mark.parametrize(
    ("body", "where"),
    [
        ("HoldsAt(F," + "9" * 5000 + ").\n", "7:11"),
        ("HoldsAt(F,0) & " + "9" * 4301 + " > 1.\n", "7:16"),
        ("sort n\nrange n 0 " + "9" * 19 + "\n", "8:11"),
        ("sort n\nrange n -" + "9" * 19 + " 1\n", "8:9"),
    ],
    ids=["argument", "comparison", "range-high", "range-low"],
)
def test_huge_integer_literals_are_located(tmp_path, capsys, body, where):
    path = write_e(tmp_path, body)
    err = bad(capsys, "dec", str(path))
    assert err.startswith(f"{path}:{where}: integer literal with"), err
    assert "(at most 18)" in err


def test_the_largest_integer_literal_is_accepted(tmp_path, capsys):
    path = write_e(tmp_path, "HoldsAt(F,0) & " + "9" * 18 + " > 1.\n")
    rc, out, _err = run(capsys, "dec", str(path))
    assert rc == 0 and "1 model" in out


# ---------------------------------------------------------------- division by zero in plans


@pytest.mark.parametrize("name", ["/", "MOD"])
def test_dividing_builtins_share_the_division_by_zero_error(name):
    from fractions import Fraction

    from seecer.cpl.natives import NATIVES, NativeError

    for zero in (0, Fraction(0)):
        with pytest.raises(NativeError, match="^division by zero$"):
            NATIVES[name](1, zero)


def test_mod_keeps_the_divisors_sign():
    from fractions import Fraction

    from seecer.cpl.natives import NATIVES

    mod = NATIVES["MOD"]
    assert (mod(-7, 3), mod(7, -3), mod(7, 3)) == (2, -2, 1)
    assert mod(Fraction(7, 2), 1) == Fraction(1, 2) and mod(Fraction(4, 2), 1) == 0


def test_mod_by_zero_in_a_plan_is_the_same_run_time_error_as_division(tmp_path, capsys):
    """`(mod 1 0)` was an internal error (ZeroDivisionError); it is `(/ 1 0)`'s error."""
    results = []
    for op in ("/", "mod"):
        plan = tmp_path / f"{op.strip('/') or 'div'}.lisp"
        plan.write_text(f"(defun main ()\n  ({op} 1 0))\n")
        rc, out, err = run(capsys, "verify", str(plan), "--env", PLAN_E)
        # a reachable run-time error: NoRuntimeError's counterexample names it
        assert f"{plan}:2:3: " in out and "division by zero" in out, out + err
        results.append(rc)
    assert results[0] == results[1] == 1


# ---------------------------------------------------------------- grounding budget


def vacuum_with_horizon(tmp_path: Path, last: int) -> Path:
    """vacuum.e with `range time 0 last` appended (its sentence on line 25 is
    `[room1,room2,time] ...`, 3 x 2 x 2 bindings per timepoint)."""
    text = (VACUUM / "vacuum.e").read_text() + f"range time 0 {last}\n"
    path = tmp_path / "vacuum_long.e"
    path.write_text(text)
    return path


def test_a_huge_time_range_is_refused_before_grounding(tmp_path, capsys):
    path = vacuum_with_horizon(tmp_path, 100_000)
    err = bad(capsys, "dec", str(path)).splitlines()[-1]  # after the note on properties
    assert err == (
        f"{path}:25:1: grounding needs ~7,000,072 instances over 100001 timepoints, "
        "most of them (~1,200,012) for this sentence; raise --max-instances (now 2,000,000)"
    )


def test_a_huge_sort_under_three_variables_names_the_sentence(tmp_path, capsys):
    constants = ", ".join(f"C{i}" for i in range(5000))
    path = tmp_path / "big.e"
    path.write_text(
        "load foundations/Root.e\nload foundations/EC.e\nsort thing\nfluent F\n"
        f"thing {constants}\npredicate P(thing, thing, thing)\n"
        "range time 0 1\nrange offset 1 1\n"
        "[thing1, thing2, thing3] P(thing1, thing2, thing3) -> HoldsAt(F, 0).\n"
    )
    err = bad(capsys, "dec", str(path))
    # 5000^3 bindings, each grounding an antecedent and a consequent.
    assert err == (
        f"{path}:9:1: grounding this sentence needs ~250,000,000,000 instances; "
        "raise --max-instances (now 2,000,000)"
    )


def test_too_many_fluents_blame_the_dec_axioms_at_the_time_range(tmp_path, capsys):
    constants = ", ".join(f"C{i}" for i in range(2000))
    path = tmp_path / "fluents.e"
    path.write_text(
        "load foundations/Root.e\nload foundations/EC.e\nsort thing\nfluent G(thing, thing)\n"
        f"thing {constants}\nrange time 0 1\nrange offset 1 1\n"
    )
    err = bad(capsys, "dec", str(path))
    assert err == (
        f"{path}:6:1: grounding the DEC axioms (4,000,000 fluents x 2 timepoints) needs "
        "~8,000,000 instances; raise --max-instances (now 2,000,000)"
    )


def test_max_instances_is_a_flag_of_every_grounding_command(tmp_path, capsys):
    path = vacuum_with_horizon(tmp_path, 3)
    assert run(capsys, "dec", str(path), "--max-instances", "1000")[0] == 0
    assert "raise --max-instances (now 100)" in bad(
        capsys, "dec", str(path), "--max-instances", "100"
    )
    # 0: no limit.
    assert run(capsys, "dec", str(path), "--max-instances", "0")[0] == 0
    assert "--max-instances -1" in bad(capsys, "dec", str(path), "--max-instances", "-1")
    # The horizon of `sequence` comes from the actions: 6 actions, 7 timepoints.
    err = bad(capsys, "sequence", VACUUM_E, *["Left"] * 6, "--max-instances", "200")
    assert err.startswith(f"{VACUUM_E}:25:1: grounding needs ~492 instances over 7 timepoints")
    assert run(capsys, "sequence", VACUUM_E, *["Left"] * 6, "--max-instances", "500")[0] == 1


def test_max_instances_bounds_the_growing_horizon_of_verify(capsys):
    # The plan's 6 actions need 7 timepoints: 583 estimated instances.
    assert run(capsys, *VERIFY, "--max-instances", "583")[0] == 0
    err = bad(capsys, *VERIFY, "--max-instances", "582")
    assert "grounding needs ~583 instances over 7 timepoints" in err


def test_the_budget_estimate_is_a_polynomial_in_the_horizon():
    from seecer.dec.budget import GroundingBudget, _at
    from seecer.dec.reasoner import load_domain

    budget = GroundingBudget(load_domain(PLAN_E))
    values = [_at(budget.total, t) for t in range(1, 8)]
    assert values == [85, 168, 251, 334, 417, 500, 583]  # 83 per timepoint, 2 fixed


def test_every_shipped_and_corpus_example_is_well_under_the_default():
    """The default must never refuse a real model: every `.e` in examples/ and in the
    DEC reasoner's corpus needs under a fifth of it at its own horizon."""
    from conftest import SHARED

    from seecer.dec.budget import DEFAULT_MAX_INSTANCES, GroundingBudget, _at
    from seecer.dec.reasoner import load_domain
    from seecer.errors import SeecerError

    files = sorted((ROOT / "examples").rglob("*.e"))
    if SHARED.is_dir():
        files += sorted((SHARED / "examples").rglob("*.e"))
    worst, checked = (0, ""), 0
    for path in files:
        try:
            dom = load_domain(str(path), [str(SHARED)])
            tmin, tmax = dom.time_range()
        except SeecerError:
            continue  # fragments meant to be loaded by others, files without a horizon
        need = _at(GroundingBudget(dom).total, tmax - tmin + 1)
        worst = max(worst, (need, str(path)))
        checked += 1
    assert checked >= 20
    assert worst[0] * 5 < DEFAULT_MAX_INSTANCES, worst
