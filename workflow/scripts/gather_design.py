"""Join the chunks of the design map; write the table, its largest errors and its numbers."""

from pathlib import Path

import pandas as pd

from piperobot.config import DesignStudy
from piperobot.io import write_table
from piperobot.jobs import job_log, read_input_table
from piperobot.latex.cases import macros_tex
from piperobot.studies.design import design_macros, largest_errors

with job_log(snakemake.log[0], "gather_design") as log:
    study = DesignStudy.model_validate_json(snakemake.params.study)
    table = pd.concat([read_input_table(p) for p in snakemake.input.chunks], ignore_index=True)
    out = snakemake.output
    write_table(table, snakemake.params.study, out.table)
    largest = largest_errors(table)
    largest.to_csv(out.largest, index=False)
    values = design_macros(table, study)
    Path(out.macros).write_text(macros_tex(values, "Numbers of the design map"))
    log.info("%d rows; largest errors:\n%s", len(table), largest.to_string(index=False))
