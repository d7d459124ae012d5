"""Make docs/report.png, the README's picture of an HTML report.

Runs `seecer verify --html` on the vacuum mutant that never cleans the second
room, opens the report in headless Chromium (Debian's `chromium`, driven by
Playwright for Python) and screenshots the page. Usage, from the repository root:

    PYTHONPATH=src python docs/report_screenshot.py [OUT.png] [--plan P --env E]

The browser is the one `tests/test_html_browser.py` uses (`CHROMIUM` or
/usr/bin/chromium).
"""

from __future__ import annotations

import argparse
import os
import shutil
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
VACUUM = ROOT / "examples" / "vacuum"


def chromium_path() -> str | None:
    """Debian's chromium (Playwright's own browser download is not used)."""
    env = os.environ.get("CHROMIUM")
    if env and Path(env).exists():
        return env
    for name in ("chromium", "chromium-browser"):
        found = shutil.which(name)
        if found:
            return found
    return None


def make_report(plan: Path, env: Path, out: Path) -> int:
    """Write the HTML report of `seecer verify plan --env env` to `out`; the exit code."""
    from seecer.cli import main

    return main(["verify", str(plan), "--env", str(env), "--html", str(out)])


def screenshot(html: Path, png: Path, width: int = 1200) -> None:
    from playwright.sync_api import sync_playwright

    exe = chromium_path()
    if exe is None:
        raise SystemExit("chromium not found (apt-get install chromium)")
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=exe, args=["--no-sandbox"])
        page = browser.new_page(viewport={"width": width, "height": 900})
        page.goto(html.as_uri())
        page.click("ol.actions a.action >> nth=2")
        page.screenshot(path=str(png), full_page=True)
        browser.close()


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out", nargs="?", default=str(ROOT / "docs" / "report.png"))
    ap.add_argument("--plan", default=str(VACUUM / "vacuum_mutant_no_second_clean.lisp"))
    ap.add_argument("--env", default=str(VACUUM / "vacuum_plan.e"))
    args = ap.parse_args(argv)
    with tempfile.TemporaryDirectory() as tmp:
        html = Path(tmp) / "report.html"
        old = os.getcwd()
        os.chdir(ROOT)  # so the report names files relative to the repository
        try:
            make_report(Path(os.path.relpath(args.plan)), Path(os.path.relpath(args.env)), html)
        finally:
            os.chdir(old)
        screenshot(html, Path(args.out))
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
