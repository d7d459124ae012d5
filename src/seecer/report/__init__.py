"""Reports of verification results: HTML, SARIF and the shared JSON schema.

`seecer.report.view` reads the result of `verify`, `sequence` or `dec` into one
neutral view; `html`, `sarif` and `shared_json` write it out.
"""
