# The damping that minimizes the integral of the squared free response of a mass on a
# spring, x'' + 2 zeta wn x' + wn^2 x = 0 from x(0) = x0, x'(0) = 0. The Lyapunov equation
# A^T P + P A = -diag(1, 0) gives ISE = P11 x0^2 = x0^2 (1 + 4 zeta^2) / (4 zeta wn), least
# at zeta = 1/2: the ISE performance index of a second-order system (Dorf & Bishop, Modern
# Control Systems, Sec. 5.9 "Performance indices"). With m = 1 kg and k = 100 N/m
# (wn = 10 rad/s), c = 2 zeta wn m = 10 N*s/m. Over t_end = 5 s the response decays to
# e^-25 of x0 near the optimum, and the samples are 1 ms apart: rms(x)^2 t_end is the ISE.
study: ise_damping
kind: optimize
model: ../../models/basics/mass_spring_damper.yaml
variables:
  c: {min: 1 N*s/m, max: 40 N*s/m, start: 2 N*s/m, scale: log}
objective: {output: x, statistic: rms, goal: minimize}
algorithm: {name: cobyla, max_evaluations: 60, xtol_rel: 1e-5}
