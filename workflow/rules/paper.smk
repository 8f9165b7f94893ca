# Aggregates over all cases: metrics table, numbers for the text, the PDF.


rule make_tables:
    input:
        metrics=expand(rules.compute_metrics.output.metrics, case=CASE_IDS),
        code=TABLE_CODE,
    output:
        csv=report("results/metrics.csv", caption="../report/metrics.rst", category="Tables"),
        table="results/tables/metrics.tex",
        macros="results/tables/macros.tex",
        figures="results/tables/figures.tex",
    params:
        cases={case_id: case.model_dump_json() for case_id, case in CASES.items()},
        model=SETTINGS.model.model_dump_json(),
    log:
        "results/logs/make_tables.log",
    script:
        "../scripts/make_tables.py"


rule build_paper:
    input:
        tex="paper/main.tex",
        tables=rules.make_tables.output,
        figures=ALL_FIGURES,
    output:
        pdf=report("results/paper/main.pdf", caption="../report/paper.rst", category="Paper"),
    log:
        "results/logs/build_paper.log",
    script:
        "../scripts/build_paper.py"
