# Two long quarter-car cases (a few seconds each): long enough to be stopped mid-run
# by the batch test's SIGTERM, then finished with --resume.
study: slow_study
variants:
  - {name: proposed, model: ../../models/quarter_car/proposed_hpd.yaml}
  - {name: hydraulic, model: ../../models/quarter_car/hydraulic.yaml}
metrics:
  - {output: sprung_acc, statistic: rms}
settings: {t_end: 200 s}
