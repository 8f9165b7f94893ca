"""Gather the work-precision study's parts, search Newmark's cost of each target, write it up."""

from piperobot.atomic import write_text
from piperobot.config import ModelParams, WorkPrecisionStudy
from piperobot.jobs import job_log, read_input_table
from piperobot.latex.studies import reach_table_tex, workprecision_macros, workprecision_tex
from piperobot.studies.workprecision import gather_workprecision, part_description

with job_log(snakemake.log[0], "compute_workprecision") as log:
    study = WorkPrecisionStudy.model_validate_json(snakemake.params.study)
    model = ModelParams.model_validate_json(snakemake.params.model)
    parts = []
    for k, part in enumerate(study.parts):
        description = part_description(study, model, part)
        frames = {"cost": read_input_table(snakemake.input.cost[k], description)}
        if study.timing:
            frames["timings"] = read_input_table(snakemake.input.timings[k], description)
        parts.append(frames)
    frames = gather_workprecision(study, model, parts)
    out = snakemake.output
    write_text(frames["cost"].to_csv(index=False), out.cost)
    write_text(frames["reach"].to_csv(index=False), out.reach)
    write_text(frames["search"].to_csv(index=False), out.search)
    write_text(frames["startup"].to_csv(index=False), out.startup)
    write_text(reach_table_tex(frames["reach"]), out.table)
    if study.timing:
        write_text(frames["timings"].to_csv(index=False), out.timings)
    values = workprecision_macros(
        frames["cost"],
        frames["reach"],
        study,
        frames.get("timings"),
        frames.get("reach_time"),
        frames["search"],
        frames["startup"],
    )
    write_text(workprecision_tex(values, study.timing), out.macros)
    log.info(
        "%d settings and %d search runs; fewest calls to each error:\n%s",
        len(frames["cost"]),
        len(frames["search"]),
        frames["reach"],
    )
