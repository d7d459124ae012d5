"""The HTML report in a real browser: Debian's chromium, headless, through Playwright.

For a vacuum mutant and a supermarket mutant: the page loads with no console
errors, the failing property's row says it fails, the timeline cell of the
failing timepoint is marked, clicking an action highlights its plan line, and a
screenshot of the grid has non-blank pixels. Skipped, with the reason, when
chromium or Playwright is missing (`apt-get install chromium`, `pip install
playwright`; Playwright's own browser download is not used).
"""

from __future__ import annotations

import importlib.util
import struct
import zlib
from pathlib import Path

import pytest

from seecer.cli import main

ROOT = Path(__file__).resolve().parents[1]


def chromium_path() -> str | None:
    """The browser docs/report_screenshot.py uses (one place says where it is)."""
    spec = importlib.util.spec_from_file_location(
        "report_screenshot", ROOT / "docs" / "report_screenshot.py"
    )
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.chromium_path()


CASES = {
    "vacuum": (
        ROOT / "examples/vacuum/vacuum_mutant_no_second_clean.lisp",
        ROOT / "examples/vacuum/vacuum_plan.e",
        "AllClean",
        "5",
    ),
    "supermarket": (
        ROOT / "examples/supermarket/shopping_demo_mod1.lisp",
        ROOT / "examples/supermarket/shopping.e",
        "NoError",
        "8",  # one merged path: the first article's wrong grasp (15 when split)
    ),
}


def png_pixels(data: bytes) -> tuple[int, int, list[bytes]]:
    """Width, height and the unfiltered rows of an 8-bit RGB/RGBA PNG (what Chromium writes)."""
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    pos, idat, width, height, channels = 8, b"", 0, 0, 0
    while pos < len(data):
        (n,) = struct.unpack(">I", data[pos : pos + 4])
        kind, body = data[pos + 4 : pos + 8], data[pos + 8 : pos + 8 + n]
        pos += 12 + n
        if kind == b"IHDR":
            width, height, depth, color = struct.unpack(">IIBB", body[:10])
            assert depth == 8 and color in (2, 6), "8-bit RGB or RGBA"
            channels = 3 if color == 2 else 4
        elif kind == b"IDAT":
            idat += body
    raw = zlib.decompress(idat)
    stride = width * channels
    rows: list[bytes] = []
    prev = bytearray(stride)
    for y in range(height):
        f = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1 : (y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - channels] if i >= channels else 0
            b = prev[i]
            c = prev[i - channels] if i >= channels else 0
            if f == 1:
                line[i] = (line[i] + a) & 0xFF
            elif f == 2:
                line[i] = (line[i] + b) & 0xFF
            elif f == 3:
                line[i] = (line[i] + (a + b) // 2) & 0xFF
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                pred = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                line[i] = (line[i] + pred) & 0xFF
        rows.append(bytes(line))
        prev = line
    return width, height, rows


def non_white(data: bytes) -> int:
    """The pixels of a PNG that are not (near) white."""
    width, _, rows = png_pixels(data)
    channels = len(rows[0]) // width if rows else 3
    count = 0
    for row in rows:
        for x in range(width):
            px = row[x * channels : x * channels + 3]
            if min(px) < 230:
                count += 1
    return count


@pytest.fixture(scope="module")
def browser():
    exe = chromium_path()
    if exe is None:
        pytest.skip("chromium not installed (apt-get install chromium)")
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        pytest.skip("playwright not installed (pip install playwright)")
    with sync_playwright() as p:
        b = p.chromium.launch(executable_path=exe, args=["--no-sandbox"])
        yield b
        b.close()


@pytest.mark.parametrize("case", sorted(CASES))
def test_report_in_the_browser(browser, case: str, tmp_path: Path) -> None:
    plan, env, failing, when = CASES[case]
    html = tmp_path / "report.html"
    assert main(["verify", str(plan), "--env", str(env), "--html", str(html)]) == 1
    page = browser.new_page(viewport={"width": 1200, "height": 900})
    errors: list[str] = []
    page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.on(
        "request",
        lambda r: errors.append(f"network: {r.url}") if r.url.startswith("http") else None,
    )
    page.goto(html.as_uri())
    page.wait_for_load_state("load")

    row = page.locator(f'tr.prop[data-property="{failing}"] td.status')
    assert row.inner_text().startswith("fails")
    cells = page.locator(f"#cx1 rect.cell.failing[data-time='{when}']")
    assert cells.count() > 0
    assert page.locator(f"#cx1 rect.fail-col[data-time='{when}']").count() == 1

    action = page.locator("#cx1 ol.actions a.action").nth(1)
    target = action.get_attribute("data-target")
    assert target
    assert page.locator(".line.hl").count() == 0
    action.click()
    line = page.locator(f"[id='{target}']")
    assert "hl" in (line.get_attribute("class") or "").split()
    assert page.locator(".line.hl").count() == 1
    # Clicking the same action's diamond in the grid highlights the same line.
    page.locator("#cx1 svg g.action").nth(0).click()
    first = page.locator("#cx1 svg g.action").nth(0).get_attribute("data-target")
    assert page.locator(".line.hl").get_attribute("id") == first

    shot = page.locator("#cx1-grid").screenshot()
    box = page.locator("#cx1-grid").bounding_box()
    assert box and box["width"] > 100 and box["height"] > 50
    assert non_white(shot) > 500, "the grid is drawn"
    page.close()
    assert errors == []


def test_merged_decision_in_the_browser(browser, tmp_path: Path) -> None:
    """A merged branch is listed in the path panel with the side the model took, and
    its link highlights the plan line, which says the same."""
    import seecer
    from seecer.report.html import write_html
    from seecer.report.view import from_plan
    from seecer.verify.plan_result import MergedStep

    plan, env = CASES["vacuum"][:2]
    result = seecer.verify_plan(plan, env, only=["AllClean"]).result
    source = "(when (exe:perform (desig:a motion (type detect)))"
    result.counterexamples[0].merged = [MergedStep(str(plan), 6, 3, "branch", "then", source)]
    html = tmp_path / "merged.html"
    write_html(from_plan(result, str(plan), str(env)), str(html))
    page = browser.new_page(viewport={"width": 1200, "height": 900})
    errors: list[str] = []
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.goto(html.as_uri())
    item = page.locator("#cx1 ul.merged li.merged-branch")
    assert item.count() == 1
    assert item.inner_text().startswith(
        f"merged branch at {plan}:6:3: then (condition true in this model)"
    )
    item.locator("a.decision-link").click()
    line = page.locator(".line.hl")
    assert line.count() == 1 and line.get_attribute("id") == "cx1-s0-L6"
    assert "merged: then (condition true in this model)" in line.inner_text()
    page.close()
    assert errors == []
