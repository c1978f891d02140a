# The damping that minimizes the integral of the squared free response of a mass on a
# spring, x'' + 2 zeta wn x' + wn^2 x = 0 from x(0) = x0: ISE = x0^2 (1 + 4 zeta^2) / (4 zeta wn),
# least at zeta = 1/2 (the ISE criterion of a second-order system; Ogata, Modern Control
# Engineering, 5th ed., Sec. 5-? and Example "ISE"). With m = 1 kg and k = 100 N/m
# (wn = 10 rad/s), c = 2 zeta wn m = 10 N*s/m. Over t_end = 5 s the response has decayed
# to e^-25 of x0 near the optimum: rms(x)^2 * t_end is the ISE.
study: ise_damping
kind: optimize
model: ../../models/basics/mass_spring_damper.yaml
variables:
  c: {min: 1 N*s/m, max: 40 N*s/m, start: 2 N*s/m, scale: log}
objective: {output: x, statistic: rms, goal: minimize}
algorithm: {name: cobyla, max_evaluations: 60, xtol_rel: 1e-5}
