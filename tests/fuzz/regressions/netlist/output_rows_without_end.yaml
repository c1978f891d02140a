components:
  ground: {type: translational.ground}
  body: {type: translational.mass, mass: 1 kg}
connections:
  - [ground.p, body.p]
simulation: {output_interval: 1e-300 s}
