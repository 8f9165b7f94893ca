"""Run the work-precision study: errors and counted costs (and CPU times when asked)."""

from piperobot.atomic import write_text
from piperobot.config import ModelParams, WorkPrecisionStudy
from piperobot.jobs import job_log
from piperobot.latex.studies import reach_table_tex, workprecision_macros, workprecision_tex
from piperobot.studies.workprecision import workprecision_study

with job_log(snakemake.log[0], "compute_workprecision") as log:
    study = WorkPrecisionStudy.model_validate_json(snakemake.params.study)
    model = ModelParams.model_validate_json(snakemake.params.model)
    frames = workprecision_study(study, model)
    out = snakemake.output
    write_text(frames["cost"].to_csv(index=False), out.cost)
    write_text(frames["reach"].to_csv(index=False), out.reach)
    write_text(reach_table_tex(frames["reach"]), out.table)
    if study.timing:
        write_text(frames["timings"].to_csv(index=False), out.timings)
    values = workprecision_macros(
        frames["cost"], frames["reach"], study, frames.get("timings"), frames.get("reach_time")
    )
    write_text(workprecision_tex(values, study.timing), out.macros)
    log.info("%d settings; fewest calls to each error:\n%s", len(frames["cost"]), frames["reach"])
