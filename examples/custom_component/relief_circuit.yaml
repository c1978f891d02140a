# A pump feeding a closed line protected by the relief valve: the pressure rises until
# the valve cracks at 100 bar and then holds a little above it, the pump flow going to
# tank. Run after building the plugin in ./build:
#   hpsim run relief_circuit.yaml -o relief.csv
model: relief_circuit
plugins: [build/librelief_valve.so]
components:
  pump: {type: hydraulic.flow_source, flow: 12 L/min}
  line: {type: hydraulic.chamber, volume: 0.5 L, p0: 1 bar}
  # 300 N*s/m stands for the valve's damping orifice; with less the poppet and the line's
  # compliance sustain the classic relief-valve chatter (try --set "relief.damping=50 N*s/m").
  relief: {type: hydraulic.relief_valve, seat_diameter: 6 mm, cracking_pressure: 100 bar,
           spring_stiffness: 20 kN/m, damping: 300 N*s/m}
  tank: {type: hydraulic.tank}
connections:
  - [pump.a, line.a, relief.inlet]
  - [relief.outlet, tank.a]
outputs: {p: line.p, relief_flow: relief.flow, lift: relief.x}
simulation: {t_end: 1 s, output_interval: 1 ms, rtol: 1e-6}
