"""Build the API reference from the docstrings with pdoc, into docs/api/ (not committed).

    PYTHONPATH=src python docs/build_api.py [OUTDIR]

Documents the package top (`seecer`: `verify_plan`, `verify_sequence`,
`load_domain`, the reports and `Verdict`) and the modules under it.
`tests/test_api.py` builds it into a temporary directory.
"""

from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
MODULES = ["seecer", "seecer.api", "seecer.report", "seecer.verify", "seecer.dec", "seecer.cpl"]


def build(out: Path) -> Path:
    """Write the HTML reference into `out`; the path of its index page."""
    import pdoc
    import pdoc.render

    pdoc.render.configure(docformat="markdown", show_source=False, footer_text="seecer")
    pdoc.pdoc(*MODULES, output_directory=out)
    return out / "index.html"


def main(argv: list[str] | None = None) -> int:
    args = sys.argv[1:] if argv is None else argv
    out = Path(args[0]) if args else ROOT / "docs" / "api"
    index = build(out)
    print(f"wrote {index}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
