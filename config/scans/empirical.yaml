# An empirical force distribution (stickslip.forces.empirical) beside the analytic
# density its data were drawn from: config/data/mueth-samples.txt holds 10^4
# raw Mueth variates (a = 3, b = 0.75, beta = 1.5; scripts/example_force_data.py,
# seed 20240601). Small: 8 replicas x 10^6 intervals a point, nine T'
# (18 min wall on one core of the busy 2-core development machine, with the
# figures and the limits). Measured: alpha, beta, c1 and c2 agree within
# their 95 % intervals; lambda/d and T'_Y of the free-yield Navier fit (chi^2/dof
# ~ 3e4) do not. <V'> itself is 2-7 % lower for the empirical curve, many
# simulation standard errors but of the size of the data's own sampling
# error: the partial moments int (T' - P')^k p dP' (k = 1..3) of the density
# from 10^4 samples are 4-8 % below Mueth's at T' = 0.1 and 2 % at T' = 0.5,
# each within 1.5 standard errors of the data (its variance: 0.632 against
# 0.639). The empirical route reproduces the data; more data would tighten it.
# Only what differs from config/config.yaml (merged onto it; docs/guide/scans.md).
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
