"""The shared JSON schema's writers under their former names (`seecer.report.json`
writes them now)."""

from __future__ import annotations

from seecer.report.json import DEPRECATED, error
from seecer.report.json import dec as dec_json
from seecer.report.json import plan as verify_json
from seecer.report.json import sequence as sequence_json

error_json = error

__all__ = ["DEPRECATED", "dec_json", "error_json", "sequence_json", "verify_json"]
