"""Join the chunks of the design map into its table, each chunk checked against the study."""

import pandas as pd

from piperobot.config import DesignStudy
from piperobot.io import write_table
from piperobot.jobs import input_error, job_log, read_input_table
from piperobot.studies.design import chunk_description, chunk_problem

with job_log(snakemake.log[0], "gather_design") as log:
    study = DesignStudy.model_validate_json(snakemake.params.study)
    chunks = []
    for chunk, path in enumerate(snakemake.input.chunks):
        frame = read_input_table(path, chunk_description(study, chunk))
        if problem := chunk_problem(frame, study, chunk):
            raise input_error(path, problem)
        chunks.append(frame)
    table = pd.concat(chunks, ignore_index=True)
    write_table(table, snakemake.params.study, snakemake.output.table)
    log.info("%d rows", len(table))
