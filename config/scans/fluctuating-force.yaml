# The paper: "Even T could fluctuate ... qualitative results are not
# affected by the choice of the fluctuating force." P fluctuating (the
# paper's run, shared points) against T fluctuating, T'(t) = T' X with P' = 1.
name: fluctuating-force
description: >
  Normal force fluctuating (the paper) against tangential force fluctuating,
  default distribution, the paper's T', intervals, replicas and seed.
grid:
  T: [0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.45, 0.5, 0.55, 0.6, 0.65, 0.7, 0.75, 0.8, 0.85, 0.9, 0.95]
  mu: [0.6438]
  distribution:
    mueth: {family: mueth, a: 3.0, b: 0.75, beta: 1.5}
  fluctuating: [P, T]
  tau: [1.0]
  intervals: [4000000]
  burn_in: [1000]
  replicas: [16]
  seed: [20080101]
fit:
  T_min: 0.05
  T_max: 0.95
  bootstrap: 1000
  seed: 0
limits:
  # eq1 against the law exact at both limits, and the local exponents, on every curve.
  enabled: true
