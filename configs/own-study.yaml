# A study of one's own (README, "Your own study"): another robot's model, a
# sweep over the drive frequency, the design map at its friction ratio, all
# under a folder of its own.
#   snakemake -c2 --configfile configs/own-study.yaml
# merged over config.yaml; every key not given here keeps the paper's value.

# everything this config makes goes here, logs included: results/ is not touched
output_dir: results-own-study

# no PDF: the paper's prose is written for the paper's model, and some of its
# sentences do not hold for another one (its numbers and tables would); the
# figures, tables, metrics and the HTML report are this study's own
paper: {pdf: never}

# the model of every case and study below (dimensionless): h2 resists forward
# motion (x' > 0), h1 the rest
model: {omega: 1.0, f: 2.0, h1: 0.2, h2: 0.05, x0: 0.0, v0: 0.0}

cases:
  # the grid keeps its four cases (40 and 80 steps per period), now of this model
  sweep:
    # 26 frequencies x 2 steps x 2 methods = 104 cases, ids omega-scan-0000 ...;
    # no figures of their own: they run 50 to a chunk job, and their figure is
    # figures/sweeps/omega-scan/omega.pdf, their rows metrics.csv
    - name: omega-scan
      model: {omega: {start: 0.5, stop: 3.0, num: 26}}
      steps_per_period: [40, 80]
      method: [conventional, improved]

studies:
  # the design map sets h2 = h_ratio * h1 itself, whatever model.h2 is: 0.25 is
  # this model's 0.05 / 0.2, 0.1 a rougher forward pad
  design:
    omega: {start: 0.5, stop: 3.0, num: 200, spacing: linear}
    h_ratio: [0.1, 0.25]
