"""Compute one chunk of the design map: exact and numerical drifts at its points."""

from piperobot.config import DesignStudy, ModelParams
from piperobot.io import write_table
from piperobot.jobs import job_log
from piperobot.studies.design import chunk_description, chunk_points, design_table

with job_log(snakemake.log[0], f"compute_design_chunk {snakemake.wildcards.chunk}") as log:
    study = DesignStudy.model_validate_json(snakemake.params.study)
    model = ModelParams.model_validate_json(snakemake.params.model)
    chunk = int(snakemake.wildcards.chunk)
    points = chunk_points(study, chunk)
    table = design_table(study, model, points)
    write_table(table, chunk_description(study, chunk), snakemake.output.chunk)
    log.info("%d points, %d rows", len(points), len(table))
