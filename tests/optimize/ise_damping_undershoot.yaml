# ise_damping.yaml with the undershoot of the free response limited to 5 % of x0: the
# first minimum, x(pi/wd) = -x0 exp(-zeta pi / sqrt(1 - zeta^2)), is -0.5 mm at
# zeta = -ln 0.05 / sqrt(pi^2 + ln^2 0.05) = 0.690106 (the percent-overshoot formula;
# Ogata, Modern Control Engineering, 5th ed., Sec. 5-3). The ISE grows past zeta = 1/2,
# so the constraint is active at the optimum: c = 2 zeta wn m = 13.80212 N*s/m.
study: ise_damping_undershoot
kind: optimize
model: ../../models/basics/mass_spring_damper.yaml
variables:
  c: {min: 1 N*s/m, max: 40 N*s/m, start: 2 N*s/m, scale: log}
objective: {output: x, statistic: rms, goal: minimize}
constraints:
  - {output: x, statistic: min, min: -0.5 mm}
algorithm: {name: cobyla, max_evaluations: 60, xtol_rel: 1e-5}
