# Rebuild the paper: simulate every case, score it against the exact
# solution, draw its figures, run the studies, then write the tables, the
# numbers and the PDF.
#
#   snakemake -c2                       the whole paper (config.yaml)
#   snakemake -c2 --configfile my.yaml  your cases, merged over config.yaml

from snakemake.utils import min_version

# the floor of pyproject.toml's pipeline extra: an older Snakemake stops here, in one line
min_version("9.0")


configfile: "config.yaml"


include: "workflow/rules/common.smk"
include: "workflow/rules/cases.smk"
include: "workflow/rules/studies.smk"
include: "workflow/rules/paper.smk"


report: "workflow/report/workflow.rst"


# the last line of a build says what it made; a failed job's own line is above
onsuccess:
    if stale := stale_line():
        print(stale, file=sys.stderr)
    print(build_summary(), file=sys.stderr)


onerror:
    print(
        "piperobot: the build stopped; each failed job's line is above, its log under "
        f"{OUT}/logs/",
        file=sys.stderr,
    )


# On a cluster these run where Snakemake runs (the login node): they are
# light, read many files, and the PDF needs TeX.
localrules:
    all,
    make_tables,
    build_paper,
    gather_design,
    plot_design,
    plot_sensitivity,
    plot_workprecision,
    plot_errors,
    plot_force_residuals,
    plot_convergence,
    plot_sweep,


rule all:
    default_target: True
    input:
        expand(rules.simulate_case.output.samples, case=CASE_IDS),
        expand(rules.compute_metrics.output.metrics, case=CASE_IDS),
        expand(rules.plot_case.output, case=DRAWN),
        STUDY_FIGURE_FILES,
        SWEEP_FIGURE_FILES,
        rules.make_tables.output,
        rules.compute_convergence.output,
        rules.compute_sensitivity.output,
        rules.compute_workprecision.output,
        rules.summarise_design.output,
        rules.build_paper.output if BUILDS_PDF else [],
