# Per-case stages: simulate -> metrics, and one job for the case's three figures.


rule simulate_case:
    input:
        code=SIMULATE_CODE,
    output:
        samples="results/simulations/{case}.parquet",
    params:
        case=case_json,
    log:
        "results/logs/simulate_case/{case}.log",
    script:
        "../scripts/simulate_case.py"


rule compute_metrics:
    input:
        samples=rules.simulate_case.output.samples,
        code=METRICS_CODE,
    output:
        metrics="results/metrics/{case}.json",
    log:
        "results/logs/compute_metrics/{case}.log",
    script:
        "../scripts/compute_metrics.py"


# One rule per case, so that the figure numbers (three per case, in case
# order) can be file names while each case still reruns on its own.
for index, case_id in enumerate(CASE_IDS):
    numbers = FIGURE_NUMBERS[case_id]

    rule:
        name:
            f"plot_case_{index + 1}"
        input:
            samples=f"results/simulations/{case_id}.parquet",
            code=PLOT_CODE,
        output:
            dynamics_pdf=f"results/figures/fig{numbers['dynamics']}.pdf",
            phase_pdf=f"results/figures/fig{numbers['phase']}.pdf",
            force_pdf=f"results/figures/fig{numbers['force']}.pdf",
            dynamics_png=report(
                f"results/figures/fig{numbers['dynamics']}.png",
                caption="../report/dynamics.rst",
                category="Figures",
                subcategory=case_id,
                labels={"case": case_id, "figure": f"Fig. {int(numbers['dynamics'])}"},
            ),
            phase_png=report(
                f"results/figures/fig{numbers['phase']}.png",
                caption="../report/phase.rst",
                category="Figures",
                subcategory=case_id,
                labels={"case": case_id, "figure": f"Fig. {int(numbers['phase'])}"},
            ),
            force_png=report(
                f"results/figures/fig{numbers['force']}.png",
                caption="../report/force.rst",
                category="Figures",
                subcategory=case_id,
                labels={"case": case_id, "figure": f"Fig. {int(numbers['force'])}"},
            ),
        log:
            f"results/logs/plot_case/{case_id}.log",
        script:
            "../scripts/plot_case.py"
