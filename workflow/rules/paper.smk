# Aggregates over all cases: metrics table, numbers for the text, the PDF.


rule make_tables:
    input:
        metrics=expand(rules.compute_metrics.output.metrics, case=CASE_IDS),
        code=script_code("make_tables"),
    output:
        **{
            "csv": report(
                outputs.METRICS_TABLE, caption="../report/metrics.rst", category="Tables"
            )
        },
        **outputs.TABLES,
    log:
        outputs.log("make_tables"),
    params:
        environment=ENVIRONMENT,
        cases={case_id: case.model_dump_json() for case_id, case in CASES.items()},
        tabled=PLAN.tabled,
        # the three values of piperobot.plan.PaperFigures, which numbers the figures
        drawn=PLAN.figures.drawn,
        grid_steps=PLAN.figures.grid_steps,
        timed=PLAN.figures.timed,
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
    output:
        pdf=report(outputs.PAPER_PDF, caption="../report/paper.rst", category="Paper"),
    log:
        outputs.log("build_paper"),
    params:
        environment=ENVIRONMENT,
    script:
        "../scripts/build_paper.py"
