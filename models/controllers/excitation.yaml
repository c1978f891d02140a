# An identification input instead of a controller: a random binary command, held for
# `hold` (a few samples, so the valve and the body respond), from `start`.
subsystem: excitation
include_parameters: parameters.yaml
parameters:
  amplitude: 0.5
  hold: 30 ms
  start: 0.5 s
  excitation_seed: 7
ports:
  measurement: ~
  command: command.y
components:
  command: {type: signal.random_binary, amplitude: $amplitude, period: $hold, start: $start,
            seed: $excitation_seed}
outputs:
  command: command.y
