# The damping of a mass on a spring (m = 1 kg, k = 100 N/m, wn = 10 rad/s) that minimizes
# the integral of its squared free response from x0 = 10 mm, ISE = rms(x)^2 t_end =
# x0^2 (1 + 4 zeta^2) / (4 zeta wn) (least at zeta = 1/2: tests/optimize/ise_damping.yaml),
# with the undershoot limited to 5 % of x0. The first minimum of the response,
# x(pi / wd) = -x0 exp(-zeta pi / sqrt(1 - zeta^2)), is -0.5 mm at
# zeta = -ln 0.05 / sqrt(pi^2 + ln^2 0.05) = 0.690106 (the maximum overshoot of a
# second-order system; Ogata, Modern Control Engineering, 5th ed., Sec. 5-3). The ISE grows
# past zeta = 1/2, so the limit is active at the optimum: c = 2 zeta wn m = 13.80212 N*s/m.
# Run: hpsim optimize models/studies/optimize_damping.yaml -o damping (docs/studies.md)
study: optimize_damping
kind: optimize
model: ../basics/mass_spring_damper.yaml
variables:
  c: {min: 1 N*s/m, max: 40 N*s/m, start: 2 N*s/m, scale: log}
objective: {output: x, statistic: rms, goal: minimize}
constraints:
  - {output: x, statistic: min, min: -0.5 mm}
algorithm: {name: cobyla, max_evaluations: 60, xtol_rel: 1e-5}
