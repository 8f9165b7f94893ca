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
  # and each method's error there; chunk_size points make one job. omega is
  # spaced evenly in log(omega) (spacing: linear for even steps); forcing
  # constant keeps f, unbalance uses f * omega^2
  design:
    omega: {start: 0.1, stop: 5.0, num: 400, spacing: log}
    h_ratio: [0.05, 0.1, 0.2, 0.5]
    steps_per_period: [40, 80]
    method: [conventional, improved]
    forcing: [constant, unbalance]
    periods: 100
    chunk_size: 2000
  # both methods at every integer steps per period from start to stop and at
  # `incommensurate` non-integer ones between them (logarithmic); the
  # conventional/improved ratio of each error, and its spread
  sensitivity:
    steps_per_period: {start: 30, stop: 160}
    incommensurate: 50
    periods: 10
  # error against cost: both Newmark methods over a ladder of steps (the
  # improved one also in a batch of batch_cases identical cases, up to
  # batch_max_steps_per_period), scipy's solve_ivp solvers over rtol with
  # atol = rtol * atol_factor, with and without events at v = 0. timing: true
  # adds CPU times (median of `repeats`), which differ from machine to machine
  workprecision:
    periods: 10
    steps_per_period: [20, 40, 80, 160, 320, 640, 1280, 2560, 5120, 10240, 20480, 40960]
    # half decades: the cost of a target does not hinge on one setting
    rtol: [1.0e-2, 3.16e-3, 1.0e-3, 3.16e-4, 1.0e-4, 3.16e-5, 1.0e-5, 3.16e-6, 1.0e-6,
           3.16e-7, 1.0e-7, 3.16e-8, 1.0e-8, 3.16e-9, 1.0e-9, 3.16e-10, 1.0e-10]
    atol_factor: 1.0e-3
    solvers: [RK45, DOP853, LSODA, Radau]
    # SUNDIALS CVODE (scikit-sundae), with a root function on v
    cvode: [Adams, BDF]
    batch_cases: 10000
    batch_max_steps_per_period: 1280
    timing: false
    repeats: 3
