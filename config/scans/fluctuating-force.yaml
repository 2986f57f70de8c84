# The paper: "Even T could fluctuate ... qualitative results are not
# affected by the choice of the fluctuating force." P fluctuating (the
# paper's run, shared points) against T fluctuating, T'(t) = T' X with P' = 1.
# Only what differs from config/config.yaml (merged onto it; docs/guide/scans.md).
description: >
  Normal force fluctuating (the paper) against tangential force fluctuating,
  default distribution, the paper's T', intervals, replicas and seed.
grid:
  fluctuating: [P, T]
