# The wall law at work across the chute's flowing range (docs/guide/flows.md).
# V' is exactly proportional to mu (and to tau: dV'/dt' = alpha mu (T' - P'),
# the forces of a replica depend on neither), so one simulated law gives the
# law at every wall friction: the flows rescale it (WallLaw.at) instead of
# simulating each mu_w. The grid is the paper's, so its points are shared
# with the paper's run and nothing is simulated; the limit checks are the
# paper run's, and a smaller bootstrap keeps the scan's own fits cheap.
# Only what differs from config/config.yaml (merged onto it; docs/guide/scans.md).
description: >
  The paper's wall law on an inclined chute across its flowing range, for
  eight wall frictions and three depths, in plane shear and in a vertical
  chute: the flow-rate gain of the law over no slip on (theta, mu_w).
fit:
  bootstrap: 200
limits:
  enabled: false
flows:
  enabled: true
  wall_friction: [0.4, 0.45, 0.5, 0.55, 0.6438, 0.75, 0.9, 1.2]
  chute:
    angles: [21.0, 21.5, 22.0, 22.5, 23.0, 23.5, 24.0, 24.5, 25.0, 25.5, 26.0, 26.5, 27.0, 27.5, 28.0, 28.5, 29.0, 29.5, 30.0, 30.5, 31.0, 31.5, 32.0, 32.5]
    depths: [0.01, 0.02, 0.04]
