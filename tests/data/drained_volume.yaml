# A closed litre of oil at 2 bar drawn from by 1 L/min: its pressure falls linearly through
# the vapour pressure (2000 Pa) at t = (2e5 - 2000) Pa * 1 L / (1.5 GPa * 1 L/min) = 7.92 ms.
components:
  pump: {type: hydraulic.flow_source, flow: -1 L/min}
  tank: {type: hydraulic.volume, volume: 1 L, p0: 2 bar, bulk_modulus: 1.5 GPa}
connections:
  - [pump.a, tank.a]
outputs: {p: tank.a}
simulation: {t_end: 2 s}
