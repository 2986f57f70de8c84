"""Write config/data/mueth-samples.txt, the example data of the empirical force family.

Not a Snakemake script: run it by hand to remake the shipped file,

    python scripts/example_force_data.py [config/data/mueth-samples.txt]

10 000 raw Mueth variates (a = 3, b = 0.75, beta = 1.5; stickslip.forces.distributions.example_samples)
drawn with seed 20240601, written with 6 significant digits, one a line.
"""

import sys
from pathlib import Path

from stickslip.forces.distributions import example_samples

N, SEED = 10_000, 20240601

path = Path(sys.argv[1] if len(sys.argv) > 1 else "config/data/mueth-samples.txt")
samples = example_samples(N, SEED)
header = (
    f"# {N} forces drawn from the Mueth et al. (1998) density a (1 - b exp(-f^2)) exp(-beta f),\n"
    f"# a = 3, b = 0.75, beta = 1.5, in its own units (mean 0.97705), by\n"
    f"# scripts/example_force_data.py: stickslip.forces.distributions.example_samples({N}, seed={SEED}), 6 digits.\n"
)
path.write_text(header + "".join(f"{value:.6g}\n" for value in samples))
print(f"{path}: {N} samples, mean {samples.mean():.5f}, variance {samples.var(ddof=1):.5f}")
