# The paper's claim: "results do not depend on the particular choice of the
# distribution, apart from ... the existence of a cutoff value". The default
# (Mueth et al.) against four other unit-mean distributions; the default
# curve is the paper's run (same points, results/points/ shared).
name: distributions
description: >
  The default force distribution (Mueth et al.) against exponential, uniform,
  gamma and half-normal forces of unit mean; P fluctuating, the paper's
  intervals, replicas and seed.
grid:
  T: [0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.85, 0.9, 0.95]
  mu: [0.6438]
  distribution:
    mueth: {family: mueth, a: 3.0, b: 0.75, beta: 1.5}
    exponential: {family: exponential}
    uniform: {family: uniform, low: 0.0, high: 2.0}
    gamma: {family: gamma, k: 2.0}
    halfnormal: {family: halfnormal}
  fluctuating: [P]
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
