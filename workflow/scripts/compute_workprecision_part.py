"""Run one part of the work-precision study (Newmark, or one solver): its rows of the cost."""

from piperobot.config import ModelParams, WorkPrecisionStudy
from piperobot.io import write_table
from piperobot.jobs import job_log
from piperobot.studies.workprecision import part_description, workprecision_part

part = snakemake.wildcards.part
with job_log(snakemake.log[0], f"compute_workprecision_part {part}") as log:
    study = WorkPrecisionStudy.model_validate_json(snakemake.params.study)
    model = ModelParams.model_validate_json(snakemake.params.model)
    frames = workprecision_part(study, model, part)
    description = part_description(study, model, part)
    write_table(frames["cost"], description, snakemake.output.cost)
    if study.timing:
        write_table(frames["timings"], description, snakemake.output.timings)
    log.info("%s: %d settings", part, len(frames["cost"]))
