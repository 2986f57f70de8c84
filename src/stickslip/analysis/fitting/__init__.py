"""The fits of the paper's wall laws to the curves of a run, their replica bootstrap and their product (fits.nc).

How the curves are fitted, and why the bootstrap resamples whole replicas, is
in the guide (``docs/guide/model.md``, "How a curve is fitted").
"""
