"""The reconciliation with the paper: every reading of the simulation ranked against the paper's constants (reconcile.nc).

What a reading is and how readings are ranked is in the guide (``docs/guide/reconciliation.md``).
"""
