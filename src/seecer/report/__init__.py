"""Reports of verification results: HTML, SARIF and the shared JSON schema.

`seecer.report.view` reads the result of `verify`, `sequence` or `dec` into one
neutral view; `html`, `sarif` and `shared_json` write it out.

On top of the layers: it may import `seecer.verify`, `seecer.dec` and everything below
them, nothing from `seecer.api` or `seecer.cli`; nothing below imports it
(tests/test_layers.py checks it).
"""
