# models/studies/optimize_damping.yaml over three masses (an enumerated variable: an outer loop of
# local optimizations), two starts each. At the undershoot limit zeta = 0.690106 for every
# mass, c = 2 zeta sqrt(k m), and the ISE x0^2 (1 + 4 zeta^2) / (4 zeta wn) grows with
# sqrt(m): the lightest mass, 1 kg with c = 13.80212 N*s/m, is the optimum.
study: ise_mass_choice
kind: optimize
model: ../../models/basics/mass_spring_damper.yaml
variables:
  c: {min: 1 N*s/m, max: 40 N*s/m, start: 2 N*s/m, scale: log}
  m: {choice: [2 kg, 1 kg, 3 kg]}
objective: {output: x, statistic: rms, goal: minimize}
constraints:
  - {output: x, statistic: min, min: -0.5 mm}
algorithm: {name: cobyla, max_evaluations: 60, xtol_rel: 1e-5}
multistart: 2
