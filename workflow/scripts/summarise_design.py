"""Summarise the design map: refined largest errors, switch offsets, the numbers of the text."""

from piperobot.atomic import write_text
from piperobot.config import DesignStudy, ModelParams
from piperobot.jobs import job_log, read_input_table
from piperobot.latex.studies import design_macros
from piperobot.latex.text import macros_tex
from piperobot.studies.design import design_summary, quasi_static_ratios

with job_log(snakemake.log[0], "summarise_design") as log:
    study = DesignStudy.model_validate_json(snakemake.params.study)
    model = ModelParams.model_validate_json(snakemake.params.model)
    table = read_input_table(snakemake.input.table, snakemake.params.study)
    summary = design_summary(table, study, model)
    out = snakemake.output
    write_text(summary["largest"].to_csv(index=False), out.largest)
    write_text(summary["offsets"].to_csv(index=False), out.offsets)
    write_text(summary["weak"].to_csv(index=False), out.weak)
    values = design_macros(summary, quasi_static_ratios(table), study, model.h1)
    write_text(macros_tex(values, "Numbers of the design map"), out.macros)
    log.info("largest errors, refined:\n%s", summary["largest"].to_string(index=False))
