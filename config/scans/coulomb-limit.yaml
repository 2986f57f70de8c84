# Near T' = 1 the particle almost never sticks and V' is a random walk with
# drift -mu (1 - T') reflected at 0; its diffusion is mu^2 sigma^2 per unit
# time (sigma^2 the variance of the node force, tau = 1), so
# <V'> (1 - T') -> mu sigma^2 / 2 (0.3194 mu for the default, 0.5 mu for
# exponential forces), whichever force fluctuates. The T' up to 0.95 are
# points of the paper's run and of the distributions and fluctuating-force
# scans. The relaxation time of the walk, sigma^2/(1 - T')^2 <= 1e4
# intervals, is far below the 4e6 averaged over.
# Only what differs from config/config.yaml (merged onto it; docs/guide/scans.md).
description: >
  T' up to 0.99 for the default and exponential forces, P and T fluctuating,
  against the exact limit <V'>(1 - T') -> mu sigma^2 / 2.
grid:
  T: [0.5, 0.6, 0.7, 0.8, 0.85, 0.9, 0.95, 0.96, 0.97, 0.98, 0.99]
  distribution:
    exponential: {family: exponential}
  fluctuating: [P, T]
fit:
  T_max: 0.99
summary:
  coulomb_limit: true
