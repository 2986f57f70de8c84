# The reconciliation of reconcile.yaml with forward Euler at dt = 0.01 too
# (opt-in: snakemake --config scan=reconcile-euler). It costs about 100 steps
# per interval, more than every other curve together, and changes no
# constant beyond its standard error against the exact integrator: this
# run's reconcile.md says by how much ("Which choices matter").
# A scan inherits config/config.yaml only, so everything else repeats
# reconcile.yaml (tests/unit/test_reconcile_euler_scan.py checks that it does).
description: >
  The readings of the paper's unstated method: force normalised to unit
  mean or as written, exact or forward-Euler integration (dt 0.1, 0.01),
  crossed with three estimators, three T' grids, three T' windows and the
  fit conventions, ranked against the paper's five constants.
grid:
  distribution:
    mueth: null
    unit-mean: {family: mueth, a: 3.0, b: 0.75, beta: 1.5}
    as-written: {family: mueth, a: 3.0, b: 0.75, beta: 1.5, normalisation: as-written}
  integrator: [exact, euler-0.1, euler-0.01]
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
