"""`--html` reports of verify, sequence and dec, read back with an HTML parser.

The browser test (`test_html_browser.py`) checks the page as a user sees it; here
the document's structure: verdict, property rows, the marked grid cells, links
from actions to plan lines, and that nothing is loaded from the network.
"""

from __future__ import annotations

from html.parser import HTMLParser
from pathlib import Path

import pytest

from seecer.cli import main

ROOT = Path(__file__).resolve().parents[1]
VAC = ROOT / "examples" / "vacuum"


class Elements(HTMLParser):
    """Every start tag with its attributes, and the ids."""

    def __init__(self) -> None:
        super().__init__()
        self.tags: list[tuple[str, dict[str, str]]] = []
        self.ids: set[str] = set()

    def handle_starttag(self, tag: str, attrs) -> None:
        a = {k: v or "" for k, v in attrs}
        self.tags.append((tag, a))
        if "id" in a:
            self.ids.add(a["id"])

    def find(self, tag: str | None = None, cls: str | None = None, **attrs: str) -> list[dict]:
        out = []
        for t, a in self.tags:
            if tag is not None and t != tag:
                continue
            if cls is not None and cls not in a.get("class", "").split():
                continue
            if all(a.get(k.replace("_", "-")) == v for k, v in attrs.items()):
                out.append(a)
        return out


def parse(text: str) -> Elements:
    p = Elements()
    p.feed(text)
    return p


def run_html(tmp_path: Path, *argv: str) -> tuple[int, str]:
    out = tmp_path / "report.html"
    code = main([*argv, "--html", str(out)])
    return code, out.read_text(encoding="utf-8")


def assert_self_contained(text: str) -> None:
    p = parse(text)
    assert not p.find("link"), "no stylesheet links"
    assert all("src" not in a for _, a in p.tags if _ in ("script", "img", "iframe"))
    rest = text.replace('xmlns="http://www.w3.org/2000/svg"', "")
    assert "http://" not in rest and "https://" not in rest


def test_verify_unsafe_report(tmp_path: Path, capsys) -> None:
    plan = VAC / "vacuum_mutant_no_second_clean.lisp"
    env = str(VAC / "vacuum_plan.e")
    code, text = run_html(
        tmp_path, "verify", str(plan), "--env", env, "--first", "--no-merge-assignments"
    )
    assert code == 1
    assert "Unsafe: a property can fail: AllClean" in capsys.readouterr().out  # text kept
    assert_self_contained(text)
    p = parse(text)
    assert p.find("span", id="verdict")[0]["data-verdict"] == "unsafe"
    rows = {a["data-property"]: a["data-status"] for a in p.find("tr", cls="prop")}
    # --first stopped at AllClean's counterexample: NoCleanWhenClean is not proved.
    assert rows == {
        "AllClean": "fails",
        "NoCleanWhenClean": "unknown",
        "NoRuntimeError": "unknown",
        "NoUncaughtFailure": "unknown",
    }
    failing = p.find("rect", cls="failing")
    assert failing and {a["data-time"] for a in failing} == {"5"}
    marked = {a["data-fluent"] for a in p.find("rect", cls="instance")}
    assert marked == {"Dirty(2)", "RobotInRoom(2)"}  # the fluents naming room=2
    assert {a["data-value"] for a in p.find("rect", data_fluent="Dirty(1)", data_time="5")} == {
        "false"
    }
    changed = {(a["data-fluent"], a["data-time"]) for a in p.find("rect", cls="changed")}
    assert ("Dirty(1)", "3") in changed and ("RobotInRoom(1)", "1") in changed
    actions = p.find("a", cls="action")
    assert [a["data-time"] for a in actions] == ["0", "1", "2", "3", "4"]
    # Each action names the plan line of its perform: lines 5..9 of the mutant.
    assert [a["data-target"] for a in actions] == [f"cx1-s0-L{n}" for n in range(5, 10)]
    for a in actions:
        assert a["data-target"] in p.ids
    decided = p.find("span", cls="decided")
    assert [a["data-line"] for a in decided] == ["6"]
    assert "ReturnVal at 2: true" in text
    # Without --first the search goes on and completes: the others hold
    # (`--only NoCleanWhenClean` on this plan is Safe).
    code, text = run_html(tmp_path, "verify", str(plan), "--env", env)
    rows = {a["data-property"]: a["data-status"] for a in parse(text).find("tr", cls="prop")}
    assert rows == {
        "AllClean": "fails",
        "NoCleanWhenClean": "holds",
        "NoRuntimeError": "holds",
        "NoUncaughtFailure": "holds",
    }


def test_verify_safe_report_has_the_path_tree(tmp_path: Path) -> None:
    code, text = run_html(  # the paper's four paths: what performs is not merged
        tmp_path,
        "verify",
        str(VAC / "vacuum.lisp"),
        "--env",
        str(VAC / "vacuum_plan.e"),
        "--no-merge-assignments",
    )
    assert code == 0
    p = parse(text)
    assert p.find("span", id="verdict")[0]["data-verdict"] == "safe"
    assert {a["data-status"] for a in p.find("tr", cls="prop")} == {"holds"}
    assert p.find("section", id="paths")
    assert 'start <span class="count">4 paths</span>' in text
    assert not p.find("section", cls="counterexample")


def test_sequence_report(tmp_path: Path) -> None:
    code, text = run_html(
        tmp_path, "sequence", str(VAC / "vacuum.e"), "Left", "Clean", "Right", "Clean"
    )
    assert code == 1
    assert_self_contained(text)
    p = parse(text)
    rows = {a["data-property"]: a["data-status"] for a in p.find("tr", cls="prop")}
    assert rows == {"AllClean": "holds", "NoCleanWhenClean": "fails"}
    assert {a["data-time"] for a in p.find("rect", cls="failing")} == {"1"}
    assert {a["data-fluent"] for a in p.find("rect", cls="instance")} == {"RobotInRoom(1)"}
    assert [a["data-time"] for a in p.find("a", cls="action")] == ["0", "1", "2", "3"]


def test_dec_report_to_stdout(capsys) -> None:
    code = main(["dec", str(ROOT / "examples" / "dec" / "robot_delivery.e"), "--html", "-"])
    assert code == 0
    out = capsys.readouterr().out
    assert out.startswith("<!DOCTYPE html>")
    assert "model 1:" not in out  # the text listing is not mixed in
    p = parse(out)
    assert p.find("span", id="verdict")[0]["data-verdict"] == "satisfiable"
    assert p.find("section", cls="counterexample")  # one section per model


def test_names_are_escaped() -> None:
    from seecer.report.html import render_html
    from seecer.report.view import ReportView

    view = ReportView("verify", "unsafe", "<script>alert(1)</script>", [], [], [], [], 0.0)
    text = render_html(view)
    assert "<script>alert(1)</script>" not in text
    assert "&lt;script&gt;alert(1)&lt;/script&gt;" in text


@pytest.mark.parametrize("command", ["dec", "sequence", "verify"])
def test_every_command_has_the_flag(command: str, capsys) -> None:
    with pytest.raises(SystemExit):
        from seecer.cli import build_parser

        build_parser().parse_args([command, "--help"])
    assert "--html FILE" in capsys.readouterr().out


def test_decisions_say_what_was_decided() -> None:
    from seecer.report.view import Decision

    def shown(what: str) -> str:
        return Decision(1, "p.lisp", 1, 1, what).shown

    # A branch records the truth of the test on its line, named by its origin.
    assert shown("ReturnVal at 4: true") == "test is true (depends on ReturnVal at 4)"
    assert shown("(<= ...): false") == "test (<= ...) is false"
    assert shown("input room: 2") == "input room = 2"
    assert shown("ReturnVal at 3: :MIDDLE-RIGHT") == "ReturnVal at 3 = :MIDDLE-RIGHT"


def test_sequence_report_shows_every_formula(tmp_path: Path) -> None:
    code, text = run_html(tmp_path, "sequence", str(VAC / "vacuum.e"), "Left", "Clean", "Right")
    assert code == 1
    # The formulas come from the environment, also for a property with no counterexample.
    assert "[room] !HoldsAt(Dirty(room),End)" in text
    assert "HoldsAt(RobotInRoom(room),time) -&gt; HoldsAt(Dirty(room),time)" in text


class Text(HTMLParser):
    """The text of the elements with a class, each as one string."""

    def __init__(self, cls: str) -> None:
        super().__init__()
        self.cls, self.depth, self.found = cls, 0, []

    def handle_starttag(self, tag: str, attrs) -> None:
        classes = (dict(attrs).get("class") or "").split()
        if self.depth:
            self.depth += 1
        elif self.cls in classes:
            self.depth = 1
            self.found.append("")

    def handle_endtag(self, tag: str) -> None:
        if self.depth:
            self.depth -= 1

    def handle_data(self, data: str) -> None:
        if self.depth:
            self.found[-1] += data


def texts(html: str, cls: str) -> list[str]:
    t = Text(cls)
    t.feed(html)
    return t.found


def merged_report(plan: Path, merged: list) -> str:
    """The HTML report of the first counterexample of `plan`, with `merged` steps
    (what the plan search records where it merged a branch or a perform)."""
    import seecer
    from seecer.report.html import render_html
    from seecer.report.view import from_plan

    env = VAC / "vacuum_plan.e"
    result = seecer.verify_plan(plan, env, only=["AllClean"]).result
    result.counterexamples[0].merged = merged
    return render_html(from_plan(result, str(plan), str(env)))


def test_merged_decisions_are_shown_with_the_side_the_model_took() -> None:
    """Issue 15: a branch or a perform merged into one path (no decision of its own)
    shows, in the path panel and on its plan line, which side held in the model."""
    from seecer.verify.plan_result import MergedStep

    plan = VAC / "vacuum_mutant_no_second_clean.lisp"
    source = "(when (exe:perform (desig:a motion (type detect)))"
    merged = [
        MergedStep(str(plan), 6, 3, "branch", "then", source),
        MergedStep(str(plan), 9, 3, "perform", "#<MOTION-DESIGNATOR ((TYPE DETECT))>", "", 4),
        MergedStep(str(plan), 6, 3, "branch", "else", source),
    ]
    text = merged_report(plan, merged)
    assert texts(text, "merged-branch") == [
        f"merged branch at {plan}:6:3: then (condition true in this model) {source}",
        f"merged branch at {plan}:6:3: else (condition false in this model) {source}",
    ]
    assert texts(text, "merged-perform") == [
        f"merged perform at {plan}:9:3: #<MOTION-DESIGNATOR ((TYPE DETECT))> "
        "(the option performed in this model)"
    ]
    p = parse(text)
    lines = p.find("span", cls="merged")
    assert [a["data-line"] for a in lines] == ["6", "9"]
    assert [a["id"] for a in lines] == ["cx1-s0-L6", "cx1-s0-L9"]
    links = [a["data-target"] for a in p.find("a", cls="decision-link")]
    assert links[-3:] == ["cx1-s0-L6", "cx1-s0-L9", "cx1-s0-L6"]  # after the decision's
    on_line = texts(text, "merged-taken")
    assert "\u2190 merged: then (condition true in this model)" in on_line
    assert "\u2190 merged: else (condition false in this model)" in on_line
    assert_self_contained(text)


def test_no_merged_decisions_no_merged_panel() -> None:
    text = merged_report(VAC / "vacuum_mutant_no_second_clean.lisp", [])
    assert "merged" not in text
