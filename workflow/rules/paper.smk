# Aggregates over all cases: metrics table, numbers for the text, the PDF.


rule make_tables:
    input:
        metrics=expand(rules.compute_metrics.output.metrics, case=CASE_IDS),
        code=script_code("make_tables"),
    output:
        **{
            "csv": report(
                out(outputs.METRICS_TABLE), caption="../report/metrics.rst", category="Tables"
            ),
            "html": report(
                out(outputs.METRICS_HTML),
                caption="../report/metrics-table.rst",
                category="Tables",
            ),
        },
        **{
            f"sweep_{k}": report(
                out(outputs.sweep_table(sweep.name)),
                caption="../report/sweep-table.rst",
                category="Sweeps",
                subcategory=sweep.name,
            )
            for k, sweep in enumerate(SETTINGS.cases.sweep)
        },
        **out(outputs.TABLES),
    log:
        out(outputs.log("make_tables")),
    params:
        environment=ENVIRONMENT,
        cases={case_id: case.model_dump_json() for case_id, case in CASES.items()},
        tabled=PLAN.tabled,
        # the four values of piperobot.plan.PaperFigures, which numbers the figures
        drawn=PLAN.figures.drawn,
        grid_steps=PLAN.figures.grid_steps,
        timed=PLAN.figures.timed,
        sweep_keys=list(PLAN.figures.sweeps),
        sweeps=[sweep.model_dump_json() for sweep in SETTINGS.cases.sweep],
        model=SETTINGS.model.model_dump_json(),
    script:
        "../scripts/make_tables.py"


rule build_paper:
    input:
        pdf_planned,
        tex="paper/main.tex",
        tables=rules.make_tables.output,
        convergence=rules.compute_convergence.output,
        sensitivity=rules.compute_sensitivity.output,
        workprecision=rules.compute_workprecision.output,
        design=rules.summarise_design.output,
        figures=expand(
            [rules.plot_case.output[f"{kind}_pdf"] for kind in outputs.FIGURE_KINDS], case=DRAWN
        ),
        study_figures=[path for path in STUDY_FIGURE_FILES if path.endswith(".pdf")],
        sweep_figures=[path for path in SWEEP_FIGURE_FILES if path.endswith(".pdf")],
    output:
        pdf=report(out(outputs.PAPER_PDF), caption="../report/paper.rst", category="Paper"),
    log:
        out(outputs.log("build_paper")),
    params:
        environment=ENVIRONMENT,
    script:
        "../scripts/build_paper.py"
