# Per case: simulate, score against the exact solution, draw its three figures.


rule simulate_case:
    group:
        "cases"
    input:
        code=script_code("simulate_case"),
    output:
        samples="results/simulations/{case}.parquet",
    params:
        case=case_json,
    log:
        "results/logs/simulate_case/{case}.log",
    script:
        "../scripts/simulate_case.py"


rule compute_metrics:
    group:
        "cases"
    input:
        samples=rules.simulate_case.output.samples,
        code=script_code("compute_metrics"),
    output:
        metrics="results/metrics/{case}.json",
    log:
        "results/logs/compute_metrics/{case}.log",
    script:
        "../scripts/compute_metrics.py"


rule plot_case:
    group:
        "cases"
    input:
        samples=rules.simulate_case.output.samples,
        code=script_code("plot_case"),
    output:
        dynamics_pdf=case_figure("dynamics", "pdf"),
        phase_pdf=case_figure("phase", "pdf"),
        force_pdf=case_figure("force", "pdf"),
        dynamics_png=case_figure("dynamics", "png"),
        phase_png=case_figure("phase", "png"),
        force_png=case_figure("force", "png"),
    log:
        "results/logs/plot_case/{case}.log",
    script:
        "../scripts/plot_case.py"
