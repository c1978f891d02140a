# Table 3's orderings against the link orifices' diameter, which the paper does not give
# (docs/reproduction.md, "Interconnected suspensions"): each interconnected truck with the
# link orifices of all four axles at 2, 3 (the models' value, as the piston orifice) and
# 4.24 mm (the published HIS set's port valve), on the calibrated Case 2 sine.
# Run: hpsim batch models/studies/table3_link_diameter.yaml -j 2
study: table3_link_diameter
description: HIS, HPIS and proposed HPIS with link orifices of 2, 3 and 4.24 mm.
variants:
  - {name: standalone, model: ../interconnected/standalone.yaml}
  - {name: his_2mm, model: ../interconnected/his.yaml,
     set: {truck.link1.interconnect_diameter: 2 mm, truck.link2.interconnect_diameter: 2 mm, truck.link3.interconnect_diameter: 2 mm, truck.link4.interconnect_diameter: 2 mm}}
  - {name: his_3mm, model: ../interconnected/his.yaml,
     set: {truck.link1.interconnect_diameter: 3 mm, truck.link2.interconnect_diameter: 3 mm, truck.link3.interconnect_diameter: 3 mm, truck.link4.interconnect_diameter: 3 mm}}
  - {name: his_4.24mm, model: ../interconnected/his.yaml,
     set: {truck.link1.interconnect_diameter: 4.24 mm, truck.link2.interconnect_diameter: 4.24 mm, truck.link3.interconnect_diameter: 4.24 mm, truck.link4.interconnect_diameter: 4.24 mm}}
  - {name: hpis_2mm, model: ../interconnected/hpis.yaml,
     set: {truck.link1.interconnect_diameter: 2 mm, truck.link2.interconnect_diameter: 2 mm, truck.link3.interconnect_diameter: 2 mm, truck.link4.interconnect_diameter: 2 mm}}
  - {name: hpis_3mm, model: ../interconnected/hpis.yaml,
     set: {truck.link1.interconnect_diameter: 3 mm, truck.link2.interconnect_diameter: 3 mm, truck.link3.interconnect_diameter: 3 mm, truck.link4.interconnect_diameter: 3 mm}}
  - {name: hpis_4.24mm, model: ../interconnected/hpis.yaml,
     set: {truck.link1.interconnect_diameter: 4.24 mm, truck.link2.interconnect_diameter: 4.24 mm, truck.link3.interconnect_diameter: 4.24 mm, truck.link4.interconnect_diameter: 4.24 mm}}
  - {name: proposed_hpis_2mm, model: ../interconnected/proposed_hpis.yaml,
     set: {truck.link1.interconnect_diameter: 2 mm, truck.link2.interconnect_diameter: 2 mm, truck.link3.interconnect_diameter: 2 mm, truck.link4.interconnect_diameter: 2 mm}}
  - {name: proposed_hpis_3mm, model: ../interconnected/proposed_hpis.yaml,
     set: {truck.link1.interconnect_diameter: 3 mm, truck.link2.interconnect_diameter: 3 mm, truck.link3.interconnect_diameter: 3 mm, truck.link4.interconnect_diameter: 3 mm}}
  - {name: proposed_hpis_4.24mm, model: ../interconnected/proposed_hpis.yaml,
     set: {truck.link1.interconnect_diameter: 4.24 mm, truck.link2.interconnect_diameter: 4.24 mm, truck.link3.interconnect_diameter: 4.24 mm, truck.link4.interconnect_diameter: 4.24 mm}}
baseline: standalone
settings: {metrics_from: 2 s}
metrics:
  - {name: vertical_acceleration, output: body_az, statistic: rms}
  - {name: roll_acceleration, output: roll_acc, statistic: rms}
  - {name: pitch_acceleration, output: pitch_acc, statistic: rms}
