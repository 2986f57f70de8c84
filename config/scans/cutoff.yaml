# The paper's claim: a cut-off in the force distribution gives a yield
# stress, a finite range of T' with V' = 0. Exactly: with P fluctuating a
# LOWER cut-off P' >= p_min stops all sliding for T' < p_min; with T
# fluctuating (T'(t) = T' X, P' = 1) an UPPER cut-off X <= x_max does so for
# T' < 1/x_max. The other combinations give no yield. Truncation bounds are in
# units of the untruncated mean (docs/guide/forces.md); the predicted yields in
# final units are, for P: 0.176 ([0.2, -]) and 0.372 ([0.5, -]); for T:
# 0.311 ([-, 3]) and 0.399 ([-, 2]). T' sits half-way between them.
# Fewer intervals than the paper: the yield needs only sliding or not.
# Only what differs from config/config.yaml (merged onto it; docs/guide/scans.md).
description: >
  The default distribution truncated at a lower (0.2, 0.5) and at an upper
  (3, 2) cut-off, with P and with T fluctuating; measured yield T' (no
  sliding at all) against the predicted one.
grid:
  T: [0.05, 0.15, 0.25, 0.35, 0.45, 0.55, 0.65, 0.75, 0.85, 0.95]
  distribution:
    lower-0.2: {family: mueth, a: 3.0, b: 0.75, beta: 1.5, truncate: [0.2, null]}
    lower-0.5: {family: mueth, a: 3.0, b: 0.75, beta: 1.5, truncate: [0.5, null]}
    upper-3: {family: mueth, a: 3.0, b: 0.75, beta: 1.5, truncate: [null, 3.0]}
    upper-2: {family: mueth, a: 3.0, b: 0.75, beta: 1.5, truncate: [null, 2.0]}
  fluctuating: [P, T]
  intervals: [1000000]
  replicas: [8]
fit:
  bootstrap: 500
