# Roll-plane interconnection of one axle through two orifices (paper Eqs. 49-52):
#   in1: left rebound chamber <-> right compression chamber   (Q_In1, P1 - P4)
#   in2: left compression chamber <-> right rebound chamber   (Q_In2, P2 - P3)
# In roll the left damper extends while the right one compresses: both circuits see a
# pressure difference and flow. In bounce both dampers move alike and the two ends of
# each link are at nearly the same pressure: little flows.
subsystem: link_orifices
include_parameters: parameters.yaml
ports:
  left_rebound: in1.a
  right_compression: in1.b
  left_compression: in2.a
  right_rebound: in2.b
components:
  in1: {type: hydraulic.orifice, diameter: $interconnect_diameter, cq_max: $interconnect_cq}
  in2: {type: hydraulic.orifice, diameter: $interconnect_diameter, cq_max: $interconnect_cq}
outputs:
  q_in1: in1.flow
  q_in2: in2.flow
