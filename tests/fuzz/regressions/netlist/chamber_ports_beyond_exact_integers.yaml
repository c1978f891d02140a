components:
  c: {type: hydraulic.chamber, volume: 1 L, ports: 1e300}
