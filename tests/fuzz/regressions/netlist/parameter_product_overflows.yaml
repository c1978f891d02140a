parameters: {big: 1e200 kg}
components:
  ground: {type: translational.ground}
  body: {type: translational.mass, mass: $big * $big / 1 kg}
connections:
  - [ground.p, body.p]
