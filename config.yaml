# yaml-language-server: $schema=config.schema.json
# The paper's study. Edit, or pass your own file with --configfile (it is
# merged over this one). `piperobot check-config FILE` validates a file.

# Model of eq (1)-(2): x'' + 2h x' = f sin(omega t), 2h = 2 h2 if x' > 0 else 2 h1
model: {omega: 1.0, f: 1.0, h1: 1.0, h2: 0.1, x0: 0.0, v0: 0.0}

# Shared by every case: duration in excitation periods, and the integrator
simulation: {periods: 10, integrator: newmark}

cases:
  # every combination, step sizes outer and methods inner: Figs 1-12
  grid: {steps_per_period: [40, 80], method: [conventional, improved]}
  # more cases, each with steps_per_period (or T and a name), method, and
  # optionally name, model and simulation overrides; figures continue at 13
  # e.g. - {steps_per_period: 160, method: improved}
  extra: []

# auto: build results/paper/main.pdf when latexmk is installed; always | never
paper: {pdf: auto}
