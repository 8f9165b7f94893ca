# A small sweep for the Slurm test (tests/slurm/run_sweep.sh): the paper's
# grid, ten extra cases without figures, a 40-point design map in four
# chunks and a short convergence ladder; no PDF.
paper: {pdf: never}
cases:
  extra:
    - {steps_per_period: 30, method: conventional, figures: false}
    - {steps_per_period: 30, method: improved, figures: false}
    - {steps_per_period: 50, method: conventional, figures: false}
    - {steps_per_period: 50, method: improved, figures: false}
    - {steps_per_period: 60, method: improved, figures: false}
    - {name: soft, steps_per_period: 60, method: conventional, model: {h1: 0.5}, figures: false}
    - {name: stiff, T: 0.05, method: improved, model: {h1: 5.0}, figures: false}
    - {name: backward, steps_per_period: 40, method: improved, model: {h2: 2.0}, figures: false}
    - {name: start-moving, steps_per_period: 40, method: improved, model: {v0: 0.5}, figures: false}
    - {name: long, steps_per_period: 40, method: conventional, simulation: {periods: 30}, figures: false}
studies:
  convergence: {steps_per_period: [20, 40, 80, 160, 320], fit_from: 80}
  design:
    omega: {start: 0.2, stop: 4.0, num: 20}
    h_ratio: [0.1, 0.5]
    periods: 30
    chunk_size: 10
