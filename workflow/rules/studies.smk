# Studies beyond the paper: errors in time at each grid step size, the
# force-law residual of every grid sample, the step sensitivity, the
# convergence study, work-precision against solve_ivp and the design map.


rule plot_errors:
    input:
        planned("step", "steps"),
        samples=lambda wildcards: expand(
            rules.simulate_case.output.samples,
            case=PLAN.grid_cases_at(int(wildcards.steps)),
        ),
        code=script_code("plot_errors"),
    output:
        **study_figures("errors-n{steps}", step="2 pi / {steps}"),
    log:
        out(outputs.log("plot_errors", "n{steps}")),
    params:
        environment=ENVIRONMENT,
        cases=lambda wildcards: [
            CASES[i].model_dump_json() for i in PLAN.grid_cases_at(int(wildcards.steps))
        ],
    script:
        "../scripts/plot_errors.py"


rule plot_force_residuals:
    input:
        samples=expand(rules.simulate_case.output.samples, case=GRID_CASES),
        code=script_code("plot_force_residuals"),
    output:
        **study_figures("force-residuals"),
    log:
        out(outputs.log("plot_force_residuals")),
    params:
        environment=ENVIRONMENT,
        cases={case_id: CASES[case_id].model_dump_json() for case_id in GRID_CASES},
    script:
        "../scripts/plot_force_residuals.py"


rule compute_sensitivity:
    input:
        code=script_code("compute_sensitivity"),
    output:
        **out(outputs.study_outputs("compute_sensitivity")),
    log:
        out(outputs.log("compute_sensitivity")),
    params:
        environment=ENVIRONMENT,
        study=SETTINGS.studies.sensitivity.model_dump_json(),
        model=SETTINGS.model.model_dump_json(),
    script:
        "../scripts/compute_sensitivity.py"


rule plot_sensitivity:
    input:
        ratios=rules.compute_sensitivity.output.ratios,
        code=script_code("plot_sensitivity"),
    output:
        **study_figures("sensitivity"),
    log:
        out(outputs.log("plot_sensitivity")),
    params:
        environment=ENVIRONMENT,
    script:
        "../scripts/plot_sensitivity.py"


rule compute_workprecision_part:
    input:
        code=script_code("compute_workprecision_part"),
    output:
        **out(outputs.study_outputs("compute_workprecision_part", timed=TIMED)),
    log:
        out(outputs.log("compute_workprecision_part", "{part}")),
    wildcard_constraints:
        part="|".join(WORKPRECISION_PARTS),
    params:
        environment=ENVIRONMENT,
        study=SETTINGS.studies.workprecision.model_dump_json(),
        model=SETTINGS.model.model_dump_json(),
    script:
        "../scripts/compute_workprecision_part.py"


rule compute_workprecision:
    input:
        **(
            {
                "timings": expand(
                    rules.compute_workprecision_part.output.timings,
                    part=WORKPRECISION_PARTS,
                )
            }
            if TIMED
            else {}
        ),
        cost=expand(rules.compute_workprecision_part.output.cost, part=WORKPRECISION_PARTS),
        code=script_code("compute_workprecision"),
    output:
        **out(outputs.study_outputs("compute_workprecision", timed=TIMED)),
    log:
        out(outputs.log("compute_workprecision")),
    params:
        environment=ENVIRONMENT,
        study=SETTINGS.studies.workprecision.model_dump_json(),
        model=SETTINGS.model.model_dump_json(),
    script:
        "../scripts/compute_workprecision.py"


rule plot_workprecision:
    input:
        **({"timings": rules.compute_workprecision.output.timings} if TIMED else {}),
        cost=rules.compute_workprecision.output.cost,
        code=script_code("plot_workprecision"),
    output:
        **study_figures("workprecision", "cost"),
        **(study_figures("workprecision-time", "time") if TIMED else {}),
    log:
        out(outputs.log("plot_workprecision")),
    params:
        environment=ENVIRONMENT,
    script:
        "../scripts/plot_workprecision.py"


rule compute_convergence:
    input:
        code=script_code("compute_convergence"),
    output:
        **out(outputs.study_outputs("compute_convergence")),
    log:
        out(outputs.log("compute_convergence")),
    params:
        environment=ENVIRONMENT,
        study=SETTINGS.studies.convergence.model_dump_json(),
        model=SETTINGS.model.model_dump_json(),
    script:
        "../scripts/compute_convergence.py"


rule plot_convergence:
    input:
        errors=rules.compute_convergence.output.errors,
        code=script_code("plot_convergence"),
    output:
        **study_figures("convergence"),
    log:
        out(outputs.log("plot_convergence")),
    params:
        environment=ENVIRONMENT,
    script:
        "../scripts/plot_convergence.py"


rule compute_design_chunk:
    input:
        planned("design", "chunk"),
        code=script_code("compute_design_chunk"),
    output:
        **out(outputs.study_outputs("compute_design_chunk")),
    log:
        out(outputs.log("compute_design_chunk", "{chunk}")),
    group:
        "design"
    params:
        environment=ENVIRONMENT,
        study=SETTINGS.studies.design.model_dump_json(),
        model=SETTINGS.model.model_dump_json(),
    script:
        "../scripts/compute_design_chunk.py"


rule gather_design:
    input:
        chunks=expand(
            rules.compute_design_chunk.output.chunk,
            chunk=range(PLAN.design_chunks),
        ),
        code=script_code("gather_design"),
    output:
        **out(outputs.study_outputs("gather_design")),
    log:
        out(outputs.log("gather_design")),
    params:
        environment=ENVIRONMENT,
        study=SETTINGS.studies.design.model_dump_json(),
    script:
        "../scripts/gather_design.py"


rule summarise_design:
    input:
        table=rules.gather_design.output.table,
        code=script_code("summarise_design"),
    output:
        **out(outputs.study_outputs("summarise_design")),
    log:
        out(outputs.log("summarise_design")),
    params:
        environment=ENVIRONMENT,
        study=SETTINGS.studies.design.model_dump_json(),
        model=SETTINGS.model.model_dump_json(),
    script:
        "../scripts/summarise_design.py"


rule plot_design:
    input:
        table=rules.gather_design.output.table,
        offsets=rules.summarise_design.output.offsets,
        code=script_code("plot_design"),
    output:
        **study_figures("design-velocity", "velocity"),
        **study_figures("design-errors", "errors"),
        **study_figures("design-sawtooth", "sawtooth"),
    log:
        out(outputs.log("plot_design")),
    params:
        environment=ENVIRONMENT,
        study=SETTINGS.studies.design.model_dump_json(),
    script:
        "../scripts/plot_design.py"
