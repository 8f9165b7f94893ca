"""Draw the force-law residual of every sample of the grid cases."""

from piperobot.casedata import residuals
from piperobot.config import Case
from piperobot.jobs import job_log, read_input_samples
from piperobot.plotting.studies import residuals_figure
from piperobot.plotting.style import save_figure

with job_log(snakemake.log[0], "plot_force_residuals"):
    runs = {}
    for (case_id, text), path in zip(
        snakemake.params.cases.items(), snakemake.input.samples, strict=True
    ):
        case = Case.model_validate_json(text)
        runs[case_id] = (read_input_samples(path, case), case)
    save_figure(residuals_figure(residuals(runs)), snakemake.output.pdf, snakemake.output.png)
