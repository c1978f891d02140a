# A volume filled from a pressure source through an orifice.
# dp/dt = (B/V) q(p_s - p): compared against quadrature of dt = V dp / (B q) in the tests.
model: orifice_fill
parameters:
  supply: 100 bar
  volume: 1 L
fluid: {density: 850 kg/m^3, bulk_modulus: 1.5 GPa}
components:
  supply:  {type: hydraulic.pressure_source, pressure: $supply}
  orifice: {type: hydraulic.turbulent_orifice, diameter: 0.5 mm, cq: 0.7}
  chamber: {type: hydraulic.volume, volume: $volume, p0: 1 bar}
connections:
  - [supply.a, orifice.a]
  - [orifice.b, chamber.a]
outputs:
  p: chamber.a
  flow: orifice.flow
  supplied: supply.flow
  mass: chamber.mass
simulation: {t_end: 0.5 s, output_interval: 1 ms, rtol: 1e-8, atol: 1e-8}
