"""Verification: a fixed action sequence (`sequence`) or a CPL plan checked against
the safety and goal properties of a DEC environment, with counterexamples, lints
and text reports.

A plan run (`plan.PlanVerifier`) wires `seecer.symex`'s search and decisions to the
environment: `store` (the `ConstraintStore` over a DEC session, with scope replay),
`world` (performs as timepoints, functions, externals), `checks` (properties and
counterexamples), `split`, `parallel` and `cluster` (the search as tasks).

May import: `seecer.errors`, `seecer.source`, `seecer.stopping`, `seecer.dec`,
`seecer.cpl`, `seecer.symex` and itself. Nothing from `seecer.report`, `seecer.api` or
`seecer.cli` (tests/test_layers.py checks it).
"""
