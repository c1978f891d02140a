# As link_orifices.yaml, with each orifice at the end of a cross-over hose (a lumped
# line: compliance, laminar and turbulent friction).
subsystem: link_hoses
include_parameters: parameters.yaml
ports:
  left_rebound: in1.a
  right_compression: hose1.b
  left_compression: in2.a
  right_rebound: hose2.b
components:
  in1: {type: hydraulic.orifice, diameter: $interconnect_diameter, cq_max: $interconnect_cq}
  in2: {type: hydraulic.orifice, diameter: $interconnect_diameter, cq_max: $interconnect_cq}
  hose1: {type: hydraulic.line, diameter: $hose_diameter, length: $hose_length, p0: 7 MPa}
  hose2: {type: hydraulic.line, diameter: $hose_diameter, length: $hose_length, p0: 7 MPa}
connections:
  - [in1.b, hose1.a]
  - [in2.b, hose2.a]
outputs:
  q_in1: in1.flow
  q_in2: in2.flow
  mass_hose1: hose1.mass
  mass_hose2: hose2.mass
