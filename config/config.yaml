# The paper's setup: Artoni, Canu & Santomaso, "Effective boundary conditions
# for dense granular flows". Every key: config/schema.yaml.
name: paper
description: >
  The paper's model: normal force fluctuating with the Mueth et al. (1998)
  distribution, nodes every relaxation time, Amontons friction, T' from 0.05
  to 0.95.
# The table-driven exact sampler (schema.yaml, stream): about 5 times
# faster forces than stream 1. Every scan inherits it.
stream: 2
grid:
  T: [0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.45, 0.5, 0.55, 0.6, 0.65, 0.7, 0.75, 0.8, 0.85, 0.9, 0.95]
  # The paper does not state mu; it assumes mu_2 ~ mu for lambda/d, so we
  # take mu = mu_2 of Jop et al.'s glass beads, tan 32.76 deg (docs/guide/model.md).
  mu: [0.6438]
  distribution:
    mueth: {family: mueth, a: 3.0, b: 0.75, beta: 1.5}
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
trace:
  T: 0.5
  intervals: 12
limits:
  enabled: true
compare:
  # The comparison names the best reading of config/scans/reconcile.yaml.
  reconciliation: reconcile
flows:
  # The wall law in a chute, plane shear and a vertical chute (docs/guide/flows.md).
  enabled: true
