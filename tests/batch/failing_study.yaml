# A study with one broken variant: the batch must report it and finish the others.
study: failing_study
variants:
  - {name: good, model: ../../models/basics/mass_spring_damper.yaml}
  - {name: bad_parameter, model: ../../models/basics/mass_spring_damper.yaml, set: {m: -1 kg}}
  - {name: solver_failure, model: ../../models/basics/orifice_fill.yaml,
     set: {orifice.diameter: 1 mm}}
repeats: {spring.stiffness: [100 N/m, 400 N/m]}
metrics:
  - {output: x, statistic: rms}
settings: {t_end: 1 s}
