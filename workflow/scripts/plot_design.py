"""Draw the design map: exact mean velocity, and each method's drift error, against omega."""

from piperobot.jobs import job_log, read_input_table
from piperobot.plotting.studies import design_error_figure, design_velocity_figure
from piperobot.plotting.style import save_figure

with job_log(snakemake.log[0], "plot_design"):
    table = read_input_table(snakemake.input.table, snakemake.params.study)
    out = snakemake.output
    save_figure(design_velocity_figure(table), out.velocity_pdf, out.velocity_png)
    save_figure(design_error_figure(table), out.errors_pdf, out.errors_png)
