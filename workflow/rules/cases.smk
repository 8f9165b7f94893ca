# Per case with figures: simulate, score against the exact solution, draw its
# three figures. The cases without figures are simulated and scored a chunk
# at a time, one job per chunk, which writes the same files.


rule simulate_case:
    input:
        planned("case", "case"),
        code=script_code("simulate_case"),
    output:
        samples=out(outputs.SAMPLES),
    log:
        out(outputs.log("simulate_case", "{case}")),
    wildcard_constraints:
        case=NOT_CHUNKED,
    group:
        "cases"
    params:
        environment=ENVIRONMENT,
        case=case_json,
    script:
        "../scripts/simulate_case.py"


rule compute_metrics:
    input:
        planned("case", "case"),
        samples=rules.simulate_case.output.samples,
        code=script_code("compute_metrics"),
    output:
        metrics=out(outputs.METRICS),
    log:
        out(outputs.log("compute_metrics", "{case}")),
    wildcard_constraints:
        case=NOT_CHUNKED,
    group:
        "cases"
    params:
        environment=ENVIRONMENT,
        case=case_json,
    script:
        "../scripts/compute_metrics.py"


rule plot_case:
    input:
        planned("drawn", "case"),
        samples=rules.simulate_case.output.samples,
        code=script_code("plot_case"),
    output:
        **case_figures("pdf"),
        **case_figures("png"),
    log:
        out(outputs.log("plot_case", "{case}")),
    group:
        "cases"
    params:
        environment=ENVIRONMENT,
        case=case_json,
        # for the report's captions (the script draws from the case itself)
        described=case_described,
    script:
        "../scripts/plot_case.py"


for chunk, ids in enumerate(CASE_CHUNKS):

    rule:
        name:
            f"simulate_chunk_{chunk}"
        input:
            code=script_code("simulate_chunk"),
        output:
            samples=expand(out(outputs.SAMPLES), case=ids),
            metrics=expand(out(outputs.METRICS), case=ids),
        log:
            out(outputs.log("simulate_chunk", str(chunk))),
        group:
            "chunks"
        params:
            environment=ENVIRONMENT,
            chunk=chunk,
            ids=ids,
            cases=[CASES[case_id].model_dump_json() for case_id in ids],
        script:
            "../scripts/simulate_chunk.py"


# A chunk job by a number the config does not make (snakemake simulate_chunk_9)
rule simulate_chunk_unplanned:
    input:
        planned("chunk", "chunk"),
    output:
        "simulate_chunk_{chunk}",
    log:
        out(outputs.log("simulate_chunk", "{chunk}")),
    shell:
        "false"


# A sweep's figure against one of its swept axes, from the metrics of its cases
rule plot_sweep:
    input:
        lambda wildcards: sweep_figure_of(wildcards) and [],
        metrics=lambda wildcards: expand(
            out(outputs.METRICS), case=sweep_figure_of(wildcards)[0].ids()
        ),
        code=script_code("plot_sweep"),
    output:
        pdf=sweep_figures("pdf"),
        png=sweep_figures("png"),
    log:
        out(outputs.log("plot_sweep", "{sweep}-{axis}")),
    wildcard_constraints:
        sweep=CASE_PATTERN,
        axis=r"[A-Za-z0-9_]+",
    params:
        environment=ENVIRONMENT,
        sweep=lambda wildcards: sweep_figure_of(wildcards)[0].model_dump_json(),
        axis=lambda wildcards: sweep_figure_of(wildcards)[1],
        panel_axes=lambda wildcards: sweep_figure_of(wildcards)[2],
        cases=lambda wildcards: {
            i: CASES[i].model_dump_json() for i in sweep_figure_of(wildcards)[0].ids()
        },
    script:
        "../scripts/plot_sweep.py"
