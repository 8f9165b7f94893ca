"""Join the chunks of the design map into its table."""

import pandas as pd

from piperobot.io import write_table
from piperobot.jobs import job_log, read_input_table

with job_log(snakemake.log[0], "gather_design") as log:
    table = pd.concat([read_input_table(p) for p in snakemake.input.chunks], ignore_index=True)
    write_table(table, snakemake.params.study, snakemake.output.table)
    log.info("%d rows", len(table))
