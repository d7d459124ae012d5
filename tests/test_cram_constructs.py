"""CRAM constructs the real plan files use, on plans written here (no CRAM code).

Each test pins exact results: `seecer check` exit codes and messages, and for the
symbolic ones `seecer verify` verdicts against the vacuum world, with the concrete
oracle (`plan_oracle`) run on every value the external could take where it decides.
"""

from __future__ import annotations

import itertools
import json
from pathlib import Path

from plan_oracle import oracle

from seecer.cli import main
from seecer.verify.sequence import Verdict

ROOT = Path(__file__).resolve().parent.parent
ENV = ROOT / "examples" / "vacuum" / "vacuum_plan.e"

HELPERS = """
(defun clean-if-dirty ()
  (when (exe:perform (desig:a motion (type detect)))
    (exe:perform (desig:an action (type clean)))))
(defun go-left () (exe:perform (desig:an action (type left))))
(defun go-right () (exe:perform (desig:an action (type right))))
(defun clean () (exe:perform (desig:an action (type clean))))
"""


def _plan(body: str, values: list[str], extra: str = "") -> str:
    parts = body.split("@")
    text = parts[0]
    for value, rest in zip(values, parts[1:], strict=True):
        text += value + rest
    return HELPERS + extra + f"(defun main () {text})\n"


def verify(tmp_path: Path, capsys, text: str, name: str = "p") -> tuple[int, dict]:
    plan = tmp_path / f"{name}.lisp"
    plan.write_text(text, encoding="utf-8")
    code = main(["verify", str(plan), "--env", str(ENV), "--json", "--all"])
    return code, json.loads(capsys.readouterr().out)


def oracle_unsafe(tmp_path: Path, body: str, values: tuple[str, ...], extra: str = "") -> bool:
    """Whether some way of putting one of `values` at each "@" is Unsafe, run concretely."""
    runs = []
    for i, combo in enumerate(itertools.product(values, repeat=body.count("@"))):
        plan = tmp_path / f"variant-{i}.lisp"
        plan.write_text(_plan(body, list(combo), extra), encoding="utf-8")
        runs.extend(oracle(plan, ENV))
    return any(r.verdict is Verdict.UNSAFE for r in runs)


def check(tmp_path: Path, capsys, text: str, *flags: str) -> tuple[int, str]:
    plan = tmp_path / "c.lisp"
    plan.write_text(text, encoding="utf-8")
    code = main(["check", str(plan), *flags])
    captured = capsys.readouterr()
    return code, captured.out + captured.err


# ------------------------------------------------------------ arithmetic on externals

ARITH = "(go-left) (when (> (+ @ 1) 5) (clean-if-dirty)) (go-right) (clean-if-dirty)"


def test_arithmetic_on_an_external_gives_an_external_both_sides_explored(
    tmp_path, capsys
) -> None:
    code, data = verify(tmp_path, capsys, _plan(ARITH, ["(btr:simulate)"]))
    # the oracle: 10 cleans the left room, 0 skips it (a dirty room is left)
    assert oracle_unsafe(tmp_path, ARITH, ("10",)) is False
    assert oracle_unsafe(tmp_path, ARITH, ("0",)) is True
    assert (code, data["verdict"]) == (1, "unsafe")
    steps = [str(s) for cx in data["counterexamples"] for s in cx["path"]]
    assert any("external btr:simulate via >" in s for s in steps), steps


def test_an_unsafe_action_behind_arithmetic_on_an_external_is_never_safe(
    tmp_path, capsys
) -> None:
    # the only unsafe run is where (* x 2) is below 3: cleaning is skipped then
    body = (
        "(go-left) (let ((n (* @ 2))) (unless (< n 3) (clean-if-dirty)))"
        " (go-right) (clean-if-dirty)"
    )
    assert oracle_unsafe(tmp_path, body, ("1",)) is True
    assert oracle_unsafe(tmp_path, body, ("5",)) is False
    code, data = verify(tmp_path, capsys, _plan(body, ["(cram-tf:some-number)"]))
    assert (code, data["verdict"]) == (1, "unsafe")


def test_a_safe_plan_stays_safe_when_an_external_only_feeds_arithmetic(
    tmp_path, capsys
) -> None:
    body = "(let ((n (1+ @))) (go-left) (clean-if-dirty) (go-right) (clean-if-dirty) (list n))"
    assert oracle_unsafe(tmp_path, body, ("0",)) is False
    code, data = verify(tmp_path, capsys, _plan(body, ["(btr:simulate)"]))
    assert (code, data["verdict"]) == (0, "safe")
