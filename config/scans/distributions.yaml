# The paper's claim: "results do not depend on the particular choice of the
# distribution, apart from ... the existence of a cutoff value". The default
# (Mueth et al., inherited from config/config.yaml) against four other
# unit-mean distributions; the default curve is the paper's run (same points,
# results/points/ shared).
# Only what differs from config/config.yaml (merged onto it; docs/guide/scans.md).
description: >
  The default force distribution (Mueth et al.) against exponential, uniform,
  gamma and half-normal forces of unit mean; P fluctuating, the paper's
  intervals, replicas and seed.
grid:
  T: [0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.85, 0.9, 0.95]
  distribution:
    exponential: {family: exponential}
    uniform: {family: uniform, low: 0.0, high: 2.0}
    gamma: {family: gamma, k: 2.0}
    halfnormal: {family: halfnormal}
