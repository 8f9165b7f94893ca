"""Integrate one case to its Parquet file."""

import logging

from piperobot import Case, simulate, write_samples

logging.basicConfig(
    filename=snakemake.log[0], filemode="w", level=logging.INFO, format="%(message)s"
)
case = Case.model_validate_json(snakemake.params.case)
samples = simulate(case)
write_samples(samples, case, snakemake.output.samples)
logging.info(
    "%s: %d samples, %d zero-velocity points",
    snakemake.wildcards.case,
    len(samples),
    samples["crossing"].sum(),
)
