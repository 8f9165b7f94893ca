"""Integrate one case to its Parquet file."""

from piperobot.config import Case
from piperobot.io import write_samples
from piperobot.jobs import job_log
from piperobot.numerics.methods import simulate_columns

with job_log(snakemake.log[0], f"simulate_case {snakemake.wildcards.case}") as log:
    case = Case.model_validate_json(snakemake.params.case)
    samples = simulate_columns(case)
    write_samples(samples, case, snakemake.output.samples)
    log.info(
        "%s: %d samples, %d zero-velocity points",
        snakemake.wildcards.case,
        len(samples["t"]),
        samples["crossing"].sum(),
    )
