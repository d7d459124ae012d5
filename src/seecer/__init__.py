"""seecer: verify robot plans against a Discrete Event Calculus model of their world.

The Python API (see `seecer.api`):

- `verify_plan(plan, env, ...)`: symbolic execution of a CRAM Plan Language plan
  against a `.e` environment, returning a `PlanReport`;
- `verify_sequence(env, actions, ...)`: a fixed action sequence (strings or
  tuples), returning a `SequenceReport`;
- `load_domain(path)`: read and check a `.e` environment.

Reports have a `verdict` (`Verdict`, whose `str()` is `safe`, `unsafe` or
`unknown`; ordered Unsafe < Unknown < Safe), `counterexamples`, `to_json()`,
`to_html()` and `_repr_html_()` (a notebook shows the report inline). Bad input
raises `SeecerError`.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

__version__ = "0.1.0"

_API = {
    "verify_plan": "seecer.api",
    "verify_sequence": "seecer.api",
    "load_domain": "seecer.api",
    "PlanReport": "seecer.api",
    "SequenceReport": "seecer.api",
    "Verdict": "seecer.verify.sequence",
    "SeecerError": "seecer.errors",
}

__all__ = [
    "PlanReport",
    "SeecerError",
    "SequenceReport",
    "Verdict",
    "__version__",
    "load_domain",
    "verify_plan",
    "verify_sequence",
]

if TYPE_CHECKING:  # pragma: no cover - for type checkers and documentation tools
    from seecer.api import PlanReport, SequenceReport, load_domain, verify_plan, verify_sequence
    from seecer.errors import SeecerError
    from seecer.verify.sequence import Verdict


def __getattr__(name: str) -> Any:
    """Load the API on first use, so `import seecer.dec...` stays light."""
    module = _API.get(name)
    if module is None:
        raise AttributeError(f"module 'seecer' has no attribute {name!r}")
    import importlib

    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted([*globals(), *_API])
