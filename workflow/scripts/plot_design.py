"""Draw the design map: mean velocity and drift errors against omega, and the sawtooth."""

import pandas as pd

from piperobot.config import DesignStudy
from piperobot.jobs import job_log, read_input_table
from piperobot.plotting.studies import (
    design_error_figure,
    design_velocity_figure,
    sawtooth_figure,
)
from piperobot.plotting.style import save_figure

with job_log(snakemake.log[0], "plot_design"):
    table = read_input_table(snakemake.input.table, snakemake.params.study)
    offsets = pd.read_csv(snakemake.input.offsets)
    out = snakemake.output
    save_figure(design_velocity_figure(table), out.velocity_pdf, out.velocity_png)
    spacing = DesignStudy.model_validate_json(snakemake.params.study).omega.spacing
    save_figure(design_error_figure(table, spacing), out.errors_pdf, out.errors_png)
    save_figure(sawtooth_figure(offsets), out.sawtooth_pdf, out.sawtooth_png)
