# Per case: simulate, score against the exact solution, draw its three figures.


rule simulate_case:
    input:
        code=script_code("simulate_case"),
    output:
        samples=outputs.SAMPLES,
    log:
        "results/logs/simulate_case/{case}.log",
    group:
        "cases"
    params:
        environment=ENVIRONMENT,
        case=case_json,
    script:
        "../scripts/simulate_case.py"


rule compute_metrics:
    input:
        samples=rules.simulate_case.output.samples,
        code=script_code("compute_metrics"),
    output:
        metrics=outputs.METRICS,
    log:
        "results/logs/compute_metrics/{case}.log",
    group:
        "cases"
    params:
        environment=ENVIRONMENT,
        case=case_json,
    script:
        "../scripts/compute_metrics.py"


rule plot_case:
    input:
        samples=rules.simulate_case.output.samples,
        code=script_code("plot_case"),
    output:
        **case_figures("pdf"),
        **case_figures("png"),
    log:
        "results/logs/plot_case/{case}.log",
    group:
        "cases"
    params:
        environment=ENVIRONMENT,
        case=case_json,
    script:
        "../scripts/plot_case.py"
