# A linear quarter car on a sinusoidal road: body on a spring and damper, wheel on a
# tyre spring and damper, the road a prescribed motion under the tyre.
# Run: build/hpsim run examples/quarter_car_linear.yaml -o quarter_car.csv
model: quarter_car_linear
parameters:
  ms: 2100 kg          # sprung mass (Table 1 of the HPD truck paper)
  mus: 600 kg          # unsprung mass
  ks: 102600 N/m       # suspension stiffness
  cs: 8000 N*s/m       # suspension damping (linear stand-in for the damper)
  kus: 180000 N/m      # tyre stiffness
  cus: 6000 N*s/m      # tyre damping
  road_amplitude: 20 mm
  road_frequency: 1.5 Hz
components:
  road:       {type: translational.prescribed_motion, kind: sine, amplitude: $road_amplitude,
               frequency: $road_frequency}
  tyre:       {type: translational.spring, stiffness: $kus}
  tyre_damp:  {type: translational.damper, damping: $cus}
  wheel:      {type: translational.mass, mass: $mus}
  suspension: {type: translational.spring, stiffness: $ks}
  damper:     {type: translational.damper, damping: $cs}
  body:       {type: translational.mass, mass: $ms}
connections:
  - [road.p, tyre.a, tyre_damp.a]
  - [tyre.b, tyre_damp.b, wheel.p, suspension.a, damper.a]
  - [suspension.b, damper.b, body.p]
outputs:
  road: road.x
  sprung_disp: body.x
  sprung_acc: body.a
  unsprung_disp: wheel.x
  susp_travel: suspension.s
  tyre_force: tyre.force
simulation: {t_end: 10 s, output_interval: 5 ms, rtol: 1e-6}
