# A small study for the pipeline tests, merged over config.yaml in their
# checkouts: the paper's four cases and every study, with short ladders and a
# 20-point map, so that a build with its PDF takes seconds where the paper's
# takes minutes. The paper itself is built in full once (tests/conftest.py).
studies:
  convergence: {steps_per_period: [20, 40, 80, 160], fit_from: 40}
  design: {omega: {start: 0.5, stop: 2.0, num: 20}, h_ratio: [0.1, 0.5], periods: 20}
  sensitivity: {steps_per_period: {start: 36, stop: 84}, incommensurate: 5}
  workprecision:
    steps_per_period: [20, 40, 80, 160]
    rtol: [1.0e-3, 1.0e-4, 1.0e-5]
    solvers: [RK45, Radau]
    batch_cases: 10
    batch_max_steps_per_period: 40
