# The paper with 26 cases beyond its own four, each with figures: what the
# tables and the appendix look like when a study grows (issue: print quality).
#   snakemake -c2 --configfile configs/extra-cases.yaml
cases:
  extra:
    - {steps_per_period: 20, method: conventional}
    - {steps_per_period: 20, method: improved}
    - {steps_per_period: 30, method: conventional}
    - {steps_per_period: 30, method: improved}
    - {steps_per_period: 57, method: conventional}
    - {steps_per_period: 57, method: improved}
    - {steps_per_period: 160, method: conventional}
    - {steps_per_period: 160, method: improved}
    - {name: stiff_conventional, T: 0.05, method: conventional, model: {h1: 5.0}, simulation: {periods: 20}}
    - {name: stiff_improved, T: 0.05, method: improved, model: {h1: 5.0}, simulation: {periods: 20}}
    - {name: reversed_force, steps_per_period: 40, method: conventional, model: {f: -1.0}}
    - {name: reversed_force_improved, steps_per_period: 40, method: improved, model: {f: -1.0}}
    - {name: moving_start, steps_per_period: 40, method: conventional, model: {v0: 0.8, x0: 0.5}}
    - {name: moving_start_improved, steps_per_period: 40, method: improved, model: {v0: 0.8, x0: 0.5}}
    - {name: fast_drive, steps_per_period: 40, method: conventional, model: {omega: 3.0}}
    - {name: fast_drive_improved, steps_per_period: 40, method: improved, model: {omega: 3.0}}
    - {name: slow_drive, steps_per_period: 40, method: conventional, model: {omega: 0.3}}
    - {name: slow_drive_improved, steps_per_period: 40, method: improved, model: {omega: 0.3}}
    - {name: symmetric, steps_per_period: 40, method: conventional, model: {h2: 1.0}}
    - {name: symmetric_improved, steps_per_period: 40, method: improved, model: {h2: 1.0}}
    - {name: no_forward_friction, steps_per_period: 40, method: conventional, model: {h2: 0.0}}
    - {name: no_forward_friction_improved, steps_per_period: 40, method: improved, model: {h2: 0.0}}
    - {name: strong_force, steps_per_period: 80, method: conventional, model: {f: 4.0}}
    - {name: strong_force_improved, steps_per_period: 80, method: improved, model: {f: 4.0}}
    - {name: short_run, steps_per_period: 80, method: conventional, simulation: {periods: 2.5}}
    - {name: short_run_improved, steps_per_period: 80, method: improved, simulation: {periods: 2.5}}
