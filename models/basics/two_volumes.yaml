# Two closed volumes at different pressures equalize through an orifice: the fluid
# mass m1 + m2 is conserved.
model: two_volumes
fluid: {density: 850 kg/m^3, bulk_modulus: 1.5 GPa}
components:
  high:    {type: hydraulic.volume, volume: 0.5 L, p0: 100 bar}
  low:     {type: hydraulic.volume, volume: 2 L, p0: 5 bar}
  orifice: {type: hydraulic.turbulent_orifice, diameter: 0.3 mm}
connections:
  - [high.a, orifice.a]
  - [orifice.b, low.a]
outputs:
  p_high: high.a
  p_low: low.a
  flow: orifice.flow
  mass_high: high.mass
  mass_low: low.mass
simulation: {t_end: 2 s, output_interval: 2 ms, rtol: 1e-8, atol: 1e-9}
