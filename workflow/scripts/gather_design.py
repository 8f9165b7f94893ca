"""Join the chunks of the design map; write the table, its largest errors and its numbers."""

import pandas as pd

from piperobot.atomic import write_text
from piperobot.config import DesignStudy
from piperobot.io import write_table
from piperobot.jobs import input_error, job_log, read_input_table
from piperobot.latex.studies import design_macros
from piperobot.latex.text import macros_tex
from piperobot.studies.design import (
    chunk_description,
    chunk_problem,
    largest_errors,
    quasi_static_ratios,
)

with job_log(snakemake.log[0], "gather_design") as log:
    study = DesignStudy.model_validate_json(snakemake.params.study)
    chunks = []
    for chunk, path in enumerate(snakemake.input.chunks):
        frame = read_input_table(path, chunk_description(study, chunk))
        if problem := chunk_problem(frame, study, chunk):
            raise input_error(path, problem)
        chunks.append(frame)
    table = pd.concat(chunks, ignore_index=True)
    out = snakemake.output
    write_table(table, snakemake.params.study, out.table)
    largest = largest_errors(table)
    write_text(largest.to_csv(index=False), out.largest)
    values = design_macros(largest, quasi_static_ratios(table), study)
    write_text(macros_tex(values, "Numbers of the design map"), out.macros)
    log.info("%d rows; largest errors:\n%s", len(table), largest.to_string(index=False))
