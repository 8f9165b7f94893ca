"""Run the step sensitivity study: both methods' ratios at every step, their spread, numbers."""

from piperobot.atomic import write_text
from piperobot.config import ModelParams, SensitivityStudy
from piperobot.jobs import job_log
from piperobot.latex.studies import sensitivity_macros
from piperobot.latex.text import macros_tex
from piperobot.studies.sensitivity import sensitivity_study

with job_log(snakemake.log[0], "compute_sensitivity") as log:
    study = SensitivityStudy.model_validate_json(snakemake.params.study)
    model = ModelParams.model_validate_json(snakemake.params.model)
    frames = sensitivity_study(study, model)
    out = snakemake.output
    write_text(frames["ratios"].to_csv(index=False), out.ratios)
    write_text(frames["summary"].to_csv(index=False), out.summary)
    values = sensitivity_macros(frames["ratios"], frames["summary"], study)
    write_text(macros_tex(values, "Numbers of the step sensitivity study"), out.macros)
    log.info("%d steps; summary:\n%s", len(frames["ratios"]), frames["summary"].to_string())
