"""From the run dataset to the constants: fits, the comparison with the paper, limits, reconciliation, wall law."""
