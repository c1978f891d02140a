components:
  road: {type: vehicle.road, kind: random_steps, seed: -9e18}
