"""Rule wall_law: the wall law of every curve of a run, as NetCDF and as a plain CSV table."""

from stickslip.analysis.wall_law.law import REGIONS
from stickslip.analysis.wall_law.product import wall_law_csv, wall_law_dataset
from stickslip.logs import start_log
from stickslip.netcdf import read_dataset, write_dataset
from stickslip.products.integrity import write_checksum
from stickslip.storage import write_text

log = start_log(snakemake.log[0])
law = wall_law_dataset(
    read_dataset(snakemake.input.dataset),
    read_dataset(snakemake.input.fits),
    sources={"dataset": snakemake.input.dataset, "fits": snakemake.input.fits},
)
write_dataset(law, snakemake.output.netcdf, writer=f"Snakemake rule {snakemake.rule} (scripts/wall_law.py)")
# Its size and sha256, so that WallLaw.from_file finds any damage before the NetCDF library opens it.
write_checksum(snakemake.output.netcdf)
write_text(wall_law_csv(law), snakemake.output.csv)
for i, curve in enumerate(law["curve"].values):
    log.info(
        "%s: regions %s; T'_C = %g, limit of V'(T'_C - T') = %.6g",
        curve,
        ", ".join(REGIONS[code][0] for code in sorted(set(law["region"].values[i].tolist()))),
        float(law["coulomb_T"][i]),
        float(law["coulomb_constant"][i]),
    )
