# A lightly damped second-order plant sampled at 10 ms (1.5 Hz, zeta 0.2), for tests.
kind: discrete
sample_time: 0.01
A: [[1.9792, -0.9752], [1, 0]]
B: [[1], [0]]
C: [[0.001, 0.001]]
D: [[0]]
