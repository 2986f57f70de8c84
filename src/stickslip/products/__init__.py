"""The NetCDF products of a run: simulated points with their checksums, and the run dataset."""
