"""Draw a sweep's errors against one of its swept axes, from its cases' metrics."""

from piperobot.config import Case, Sweep
from piperobot.jobs import job_log, read_input_metrics
from piperobot.metrics import metrics_frame
from piperobot.plotting.style import save_figure
from piperobot.plotting.sweeps import sweep_figure

with job_log(snakemake.log[0], "plot_sweep") as log:
    params = snakemake.params
    sweep = Sweep.model_validate_json(params.sweep)
    cases = {i: Case.model_validate_json(text) for i, text in params.cases.items()}
    rows = {
        i: read_input_metrics(path, cases[i])
        for i, path in zip(cases, snakemake.input.metrics, strict=True)
    }
    frame = metrics_frame(rows, cases)
    x = params.axis
    panel_axes = [name.removeprefix("model.") for name in params.panel_axes]
    figure = sweep_figure(
        frame, x.removeprefix("model."), panel_axes, sweep.step_axis, sweep.log_axis(x)
    )
    save_figure(figure, snakemake.output.pdf, snakemake.output.png)
    log.info("sweep %s against %s: %d cases", sweep.name, x, len(cases))
