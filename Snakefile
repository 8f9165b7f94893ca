# Rebuild the paper: simulate every case, score it against the exact
# solution, draw its figures, then write the table, the numbers and the PDF.
#
#   snakemake -c2                       the whole paper (config.yaml)
#   snakemake -c2 --configfile my.yaml  your cases, merged over config.yaml


configfile: "config.yaml"


include: "workflow/rules/common.smk"
include: "workflow/rules/cases.smk"
include: "workflow/rules/paper.smk"


report: "workflow/report/workflow.rst"


rule all:
    input:
        expand(rules.simulate_case.output.samples, case=CASE_IDS),
        ALL_FIGURES,
        rules.make_tables.output,
        PAPER_PDF,
    default_target: True
