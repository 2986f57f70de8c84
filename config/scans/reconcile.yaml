# The reconciliation with the paper (stickslip.analysis.reconciliation.reconcile; docs/guide/reconciliation.md,
# and schema.yaml, reconcile). The paper does not say how it normalised the force (by its
# mean, 0.97705 for its Mueth parameters, or by the unit of f as written),
# how it integrated, how it averaged, on which T' grid and window it fitted,
# nor in which residual space: each curve here is one reading of the
# simulation (normalisation x integrator), and the reconcile rule crosses it
# with the estimators, T' grids, windows and fit conventions. Forward Euler
# at dt = 0.01 is not here: it gives the constants of the exact integrator to
# within their standard errors ("Which choices matter" in the reconcile.md of
# the opt-in scan reconcile-euler.yaml, which adds it) at the cost of about
# 100 steps per interval. Every curve here has 16 x 10^6 intervals per point,
# a quarter of the paper run's: its relative standard errors are twice the
# paper run's (see reconcile.md).
# Only what differs from config/config.yaml (merged onto it; docs/guide/scans.md):
# the inherited mueth curve is removed (null) and named by its reading instead.
description: >
  The readings of the paper's unstated method: force normalised to unit
  mean or as written, exact or forward-Euler integration (dt 0.1),
  crossed with three estimators, three T' grids, three T' windows and the
  fit conventions, ranked against the paper's five constants.
grid:
  distribution:
    mueth: null
    unit-mean: {family: mueth, a: 3.0, b: 0.75, beta: 1.5}
    as-written: {family: mueth, a: 3.0, b: 0.75, beta: 1.5, normalisation: as-written}
  integrator: [exact, euler-0.1]
  intervals: [1000000]
limits:
  enabled: false
reconcile:
  enabled: true
  estimators: [time, nodes, sliding]
  windows: [[0.05, 0.95], [0.1, 0.9], [0.2, 0.8]]
  T_grids:
    every-other: [0.05, 0.15, 0.25, 0.35, 0.45, 0.55, 0.65, 0.75, 0.85, 0.95]
    tenths: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9]
  bootstrap: 400
  seed: 0
  mu_range: [0.05, 5.0]
