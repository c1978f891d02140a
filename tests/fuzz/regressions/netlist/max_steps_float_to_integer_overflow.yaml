components:
  ground: {type: translational.ground}
  body: {type: translational.mass, mass: 1 kg}
connections:
  - [ground.p, body.p]
simulation: {max_steps: 1e30}
