# Studies beyond the paper: errors in time at each grid step size, the
# force-law residual of every grid sample, and the convergence study.


rule plot_errors:
    input:
        samples=lambda wildcards: expand(
            rules.simulate_case.output.samples,
            case=[i for i in GRID_CASES if CASES[i].steps_per_period == int(wildcards.steps)],
        ),
        code=script_code("plot_errors"),
    output:
        pdf="results/figures/studies/errors-n{steps}.pdf",
        png=report(
            "results/figures/studies/errors-n{steps}.png",
            caption="../report/errors.rst",
            category="Studies",
            subcategory="Errors in time",
            labels={"step": "2 pi / {steps}"},
        ),
    log:
        "results/logs/plot_errors/n{steps}.log",
    script:
        "../scripts/plot_errors.py"


rule plot_force_residuals:
    input:
        samples=expand(rules.simulate_case.output.samples, case=GRID_CASES),
        code=script_code("plot_force_residuals"),
    output:
        pdf="results/figures/studies/force-residuals.pdf",
        png=report(
            "results/figures/studies/force-residuals.png",
            caption="../report/residuals.rst",
            category="Studies",
            subcategory="Force-law residual",
        ),
    log:
        "results/logs/plot_force_residuals.log",
    script:
        "../scripts/plot_force_residuals.py"


rule compute_convergence:
    input:
        code=script_code("compute_convergence"),
    output:
        errors="results/studies/convergence/errors.csv",
        orders="results/studies/convergence/orders.csv",
        table="results/studies/convergence/orders.tex",
        macros="results/studies/convergence/macros.tex",
    params:
        study=SETTINGS.studies.convergence.model_dump_json(),
        model=SETTINGS.model.model_dump_json(),
    log:
        "results/logs/compute_convergence.log",
    script:
        "../scripts/compute_convergence.py"


rule plot_convergence:
    input:
        errors=rules.compute_convergence.output.errors,
        code=script_code("plot_convergence"),
    output:
        pdf="results/figures/studies/convergence.pdf",
        png=report(
            "results/figures/studies/convergence.png",
            caption="../report/convergence.rst",
            category="Studies",
            subcategory="Convergence",
        ),
    log:
        "results/logs/plot_convergence.log",
    script:
        "../scripts/plot_convergence.py"


rule compute_design_chunk:
    group:
        "design"
    input:
        code=script_code("compute_design_chunk"),
    output:
        chunk="results/studies/design/chunks/{chunk}.parquet",
    params:
        study=SETTINGS.studies.design.model_dump_json(),
        model=SETTINGS.model.model_dump_json(),
    log:
        "results/logs/compute_design_chunk/{chunk}.log",
    script:
        "../scripts/compute_design_chunk.py"


rule gather_design:
    input:
        chunks=expand(
            rules.compute_design_chunk.output.chunk,
            chunk=range(SETTINGS.studies.design.n_chunks),
        ),
        code=script_code("gather_design"),
    output:
        table="results/studies/design/design.parquet",
        largest="results/studies/design/largest-errors.csv",
        macros="results/studies/design/macros.tex",
    params:
        study=SETTINGS.studies.design.model_dump_json(),
    log:
        "results/logs/gather_design.log",
    script:
        "../scripts/gather_design.py"


rule plot_design:
    input:
        table=rules.gather_design.output.table,
        code=script_code("plot_design"),
    output:
        velocity_pdf="results/figures/studies/design-velocity.pdf",
        velocity_png=report(
            "results/figures/studies/design-velocity.png",
            caption="../report/design-velocity.rst",
            category="Studies",
            subcategory="Design map",
        ),
        errors_pdf="results/figures/studies/design-errors.pdf",
        errors_png=report(
            "results/figures/studies/design-errors.png",
            caption="../report/design-errors.rst",
            category="Studies",
            subcategory="Design map",
        ),
    log:
        "results/logs/plot_design.log",
    script:
        "../scripts/plot_design.py"
