"""From the run dataset to the constants, one subpackage per concern: the fits, the wall law, the comparison with the paper, the checks of a scan, the reconciliation."""
