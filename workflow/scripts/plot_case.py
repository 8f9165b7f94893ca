"""Draw the three figures of one case: dynamics, phase trajectories, force."""

from piperobot.casedata import case_figure_data
from piperobot.config import Case
from piperobot.jobs import job_log, read_input_samples
from piperobot.plotting.cases import case_figures
from piperobot.plotting.style import save_figure

with job_log(snakemake.log[0], f"plot_case {snakemake.wildcards.case}") as log:
    case = Case.model_validate_json(snakemake.params.case)
    samples = read_input_samples(snakemake.input.samples, case)
    out = snakemake.output
    for kind, figure in case_figures(case_figure_data(samples, case), case).items():
        save_figure(figure, out[f"{kind}_pdf"], out[f"{kind}_png"])
        log.info("%s figure: %s", kind, out[f"{kind}_pdf"])
