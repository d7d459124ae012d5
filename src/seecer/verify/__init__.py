"""Verification: a fixed action sequence (`sequence`) or a CPL plan (`plan`, searched
with `seecer.symex`, in parallel or on a cluster) checked against the safety and goal
properties of a DEC environment, with counterexamples, lints and text/JSON reports.

May import: `seecer.errors`, `seecer.source`, `seecer.stopping`, `seecer.dec`,
`seecer.cpl`, `seecer.symex` and itself. Nothing from `seecer.report`, `seecer.api` or
`seecer.cli` (tests/test_layers.py checks it).
"""
