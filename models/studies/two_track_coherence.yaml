# The passive truck with the proposed HPD with independent left and right wheel tracks
# (the default) and with the right tracks coherent with the left ones as on an isotropic
# road surface (vehicle.road coherence: isotropic), on the paper's Case 1 road and on an
# ISO 8608 harmonic road, averaged over three road seeds.
# Run: hpsim batch models/studies/two_track_coherence.yaml -j 2
study: two_track_coherence
description: Passive proposed-HPD truck, independent against isotropic-coherent wheel tracks.
variants:
  - {name: independent, model: ../truck/passive_proposed_hpd.yaml}
  - {name: isotropic, model: ../truck/passive_proposed_hpd.yaml,
     set: {truck.road_coherence: isotropic}}
baseline: independent
sweep:
  road_kind: [filtered_noise, iso8608]
repeats: {seed: [1, 2, 3]}
metrics:
  - {name: roll_acceleration, output: roll_acc, statistic: rms}
  - {name: roll_angle, output: roll, statistic: rms}
  - {name: pitch_acceleration, output: pitch_acc, statistic: rms}
  - {name: sprung_acceleration, output: body_az, statistic: rms}
