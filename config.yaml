# yaml-language-server: $schema=config.schema.json
# The paper's study. Edit, or pass your own file with --configfile (it is
# merged over this one). `piperobot check-config FILE` validates a file the
# way Snakemake will see it.

# Model of eq (1)-(2): x'' + 2h x' = f sin(omega t), 2h = 2 h2 if x' > 0 else 2 h1
model: {omega: 1.0, f: 1.0, h1: 1.0, h2: 0.1, x0: 0.0, v0: 0.0}

# Shared by every case: duration in excitation periods (Newmark integrates)
simulation: {periods: 10}

cases:
  # every combination, step sizes outer and methods inner: Figs 1-12.
  # figures: false simulates and scores the cases but draws nothing.
  grid: {steps_per_period: [40, 80], method: [conventional, improved], figures: true}
  # more cases, each with steps_per_period (or T and a name), method, and
  # optionally name, model and simulation overrides and figures: false;
  # figures continue at 13, in the paper's appendix
  # e.g. - {steps_per_period: 160, method: improved}
  extra: []
  # the cases with figures: false are simulated and scored chunk_size at a
  # time, one job per chunk, writing the same files as a job per case would
  chunk_size: 50

# auto: build results/paper/main.pdf when latexmk is installed; always | never.
# The text discusses the four cases of the grid above: a config without them
# needs pdf: never.
paper: {pdf: auto}

studies:
  # errors against the exact solution over step sizes; orders fitted by least
  # squares over steps_per_period >= fit_from
  convergence:
    steps_per_period: [20, 40, 80, 160, 320, 640, 1280, 2560, 5120]
    method: [conventional, improved]
    periods: 10
    fit_from: 160
  # steady drift over frequency and friction asymmetry (h2 = h_ratio * h1),
  # and each method's error there; chunk_size points make one job
  design:
    omega: {start: 0.1, stop: 5.0, num: 60}
    h_ratio: [0.05, 0.1, 0.2, 0.5]
    steps_per_period: [40, 80]
    method: [conventional, improved]
    periods: 100
    chunk_size: 2000
