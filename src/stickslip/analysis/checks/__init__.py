"""The checks of a scan: its summary along the scan axes (summary.nc) and the exact limits T' -> 0 and T' -> 1 (limits.nc).

What they check is in the guide (``docs/guide/model.md``, "The exact limits", and ``docs/guide/scans.md``).
"""
