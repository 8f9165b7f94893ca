# Aggregates over all cases: metrics table, numbers for the text, the PDF.


rule make_tables:
    input:
        metrics=expand(rules.compute_metrics.output.metrics, case=CASE_IDS),
        code=script_code("make_tables"),
    output:
        csv=report("results/metrics.csv", caption="../report/metrics.rst", category="Tables"),
        tables="results/tables/tables.tex",
        macros="results/tables/macros.tex",
        figures="results/tables/figures.tex",
        appendix="results/tables/appendix.tex",
        studyfigures="results/tables/studyfigures.tex",
    log:
        "results/logs/make_tables.log",
    params:
        cases={case_id: case.model_dump_json() for case_id, case in CASES.items()},
        drawn=DRAWN,
        grid_steps=GRID_STEPS,
        model=SETTINGS.model.model_dump_json(),
    script:
        "../scripts/make_tables.py"


def _pdfs(paths):
    return [path for path in paths if path.endswith(".pdf")]


rule build_paper:
    input:
        tex="paper/main.tex",
        tables=rules.make_tables.output,
        convergence=rules.compute_convergence.output,
        design=rules.gather_design.output,
        figures=_pdfs(expand(rules.plot_case.output, case=DRAWN)),
        study_figures=_pdfs(STUDY_FIGURE_FILES),
    output:
        pdf=report("results/paper/main.pdf", caption="../report/paper.rst", category="Paper"),
    log:
        "results/logs/build_paper.log",
    script:
        "../scripts/build_paper.py"
