"""The comparison of a run's fits with the paper's constants (comparison.json; its report is :mod:`stickslip.reports.comparison`)."""
