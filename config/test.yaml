# A tiny run for the integration tests: same products as the paper's, in seconds.
name: test
description: Tiny run for the tests.
grid:
  T: [0.2, 0.4, 0.6, 0.8]
  mu: [0.6438]
  distribution:
    mueth: {family: mueth, a: 3.0, b: 0.75, beta: 1.5}
  fluctuating: [P]
  tau: [1.0]
  intervals: [20000]
  burn_in: [100]
  replicas: [4]
  seed: [1]
fit:
  T_min: 0.05
  T_max: 0.95
  bootstrap: 50
  seed: 0
trace:
  T: 0.5
  intervals: 6
  burn_in: 50
  samples_per_interval: 50
forces:
  sample_size: 20000
  bins: 30
limits:
  enabled: true
  bootstrap: 100
compare:
  # The paper's reconciliation run is far too long for the tests (it is tested on a tiny scan).
  reconciliation: null
flows:
  # A few flows of each geometry, both sides of the plane shear's static bulk.
  enabled: true
  profile_points: 21
  chute: {angles: [24.0, 28.0], depths: [0.02]}
  plane_shear: {speeds: [0.1, 0.5]}
  vertical_chute: {normal_stresses: [300.0, 500.0]}
