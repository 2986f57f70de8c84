# V'/mu does not depend on mu (dV'/dt' = alpha mu (T' - P') and the forces of
# a replica do not depend on mu), so alpha and beta stay, c1 and lambda/d
# (free yield) scale as mu and c2 as mu^(2 - beta); the summary checks it.
# mu = 0.6438 is the paper's run (shared points). mu stays above mu_s of
# Jop et al. (0.38) so that the fixed-yield Navier fit has T'_Y < 1.
# Only what differs from config/config.yaml (merged onto it; docs/guide/scans.md).
description: >
  Three friction coefficients, the paper's 0.6438 among them; checks that
  alpha and beta stay and c1, lambda/d and c2 scale as mu, mu and mu^(2-beta).
grid:
  T: [0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.85, 0.9, 0.95]
  mu: [0.45, 0.6438, 1.0]
