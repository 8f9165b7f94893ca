"""Collect the metrics of every case: the CSV, the LaTeX tables, numbers and figure lists."""

from piperobot.atomic import write_text
from piperobot.casedata import first_switch_times
from piperobot.config import Case, ModelParams, Sweep
from piperobot.htmltable import html_table
from piperobot.jobs import job_log, read_input_metrics
from piperobot.latex.cases import appendix_tex, case_texts
from piperobot.latex.studies import study_figures_tex
from piperobot.metrics import metrics_frame
from piperobot.plan import PaperFigures

with job_log(snakemake.log[0], "make_tables") as log:
    params = snakemake.params
    cases = {i: Case.model_validate_json(text) for i, text in params.cases.items()}
    rows = {
        i: read_input_metrics(path, cases[i])
        for i, path in zip(cases, snakemake.input.metrics, strict=True)
    }
    model = ModelParams.model_validate_json(params.model)
    table = metrics_frame(rows, cases)
    write_text(table.to_csv(index=False), snakemake.output.csv)
    # the long tables hold the cases that are not a sweep's
    tabled = {i: cases[i] for i in params.tabled}
    metrics = metrics_frame({i: rows[i] for i in tabled})
    sweeps = [Sweep.model_validate_json(text) for text in params.sweeps]
    # the tables the report shows in its page: the cases that are not a sweep's, and each sweep
    shown = table[table["case"].isin(params.tabled)]
    write_text(html_table(shown, "Metrics of the cases"), snakemake.output.html)
    for k, sweep in enumerate(sweeps):
        rows_of = table[table["case"].isin(sweep.ids())]
        title = f"Sweep {sweep.name}: {sweep.size} cases"
        write_text(html_table(rows_of, title), snakemake.output[f"sweep_{k}"])
    figures = PaperFigures(
        list(params.drawn), list(params.grid_steps), bool(params.timed), tuple(params.sweep_keys)
    )
    numbers = figures.numbers
    switches = first_switch_times(model)
    texts = case_texts(
        metrics, tabled, model, figures.drawn, switches, params.environment, numbers
    )
    texts["appendix"] = appendix_tex(cases, figures.drawn, sweeps, numbers)
    texts["studyfigures"] = study_figures_tex(
        figures.grid_steps, figures.has_grid, figures.timed, numbers
    )
    for name, text in texts.items():
        write_text(text, snakemake.output[name])
    log.info("%d cases tabulated", len(cases))
