# An empirical force distribution (stickslip.empirical) beside the analytic
# density its data were drawn from: config/data/mueth-samples.txt holds 10^4
# raw Mueth variates (a = 3, b = 0.75, beta = 1.5; scripts/example_force_data.py,
# seed 20240601). The empirical route should give the analytic constants
# within the intervals; the density from 10^4 samples differs from Mueth's by
# the data's own sampling error (variance 0.632 against 0.639, each unit mean).
# Small enough to run in minutes: 8 replicas x 10^6 intervals a point, nine T'.
# Only what differs from config/config.yaml (merged onto it; config/README.md).
description: >
  The Mueth density against an empirical density built from 10^4 samples of
  it (config/data/mueth-samples.txt): does the empirical route reproduce the
  analytic constants within their intervals?
grid:
  T: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9]
  distribution:
    empirical: {family: empirical, file: config/data/mueth-samples.txt}
  intervals: [1000000]
  replicas: [8]
