# The T' -> 0 limit (stickslip.analysis.checks.limits): for a node density p(f) ~ f^(k-1)
# at 0, pairs of consecutive nodes below T' give <V'> ~ mu T'^(2k+1) and
# theta' ~ mu^2 T'^(2k+2); single nodes below T' give mu T'^(k+3) and
# mu^2 T'^(k+5); the smaller power leads. Mueth and exponential (k = 1):
# n_V = 3, local beta -> 4/3; gamma(2) (k = 2): n_V = 5 with a log factor,
# beta -> 6/5. T' dense at small values, then the paper's 0.2 ... 0.95 (the
# Mueth points of T' = 0.2 ... 0.95 are points of the paper's run). Paper
# point size: measured relative SE of <V'> at T' = 0.01 is about 1 % for
# Mueth and exponential forces, 13 % for gamma(2), whose pair events are
# expected only a few times in 16 x 4e6 intervals at T' = 0.01 (limits.md).
# Only what differs from config/config.yaml (merged onto it; docs/guide/scans.md).
description: >
  T' from 0.01 to 0.95, dense at small T', for Mueth, exponential and
  gamma(2) forces: local exponents against the small-force powers, and a
  wall law exact at both ends against eq1.
grid:
  T: [0.01, 0.014, 0.02, 0.028, 0.04, 0.056, 0.08, 0.11, 0.16, 0.2, 0.25, 0.3, 0.35, 0.4, 0.45, 0.5, 0.55, 0.6, 0.65, 0.7, 0.75, 0.8, 0.85, 0.9, 0.95]
  distribution:
    exponential: {family: exponential}
    gamma2: {family: gamma, k: 2.0}
fit:
  T_min: 0.01
limits:
  window: [0.2, 0.8]
