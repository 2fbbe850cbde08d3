# The mock-up satellite of seed §4.2: 97 g conical projectile at 3.26 km/s, catastrophic
# (EMR about 71 J/g), to the seed's 2.6 ms. The default resolution is 1.5 mm (816 246
# particles, one layer through the walls); the seed used 0.5 mm (22.8 M particles).
# About 1 h 55 min on one core of the 2-core machine (measured with the other core busy,
# docs/validation.md); checkpoints every
# 100 us let a stopped run resume where it stopped when the workflow is run again
# (docs/workflows.md). The ParaView series of 130 outputs takes about 4 GB (33 MB a frame).
case: satellite
title: "Mock-up satellite breakup, 97 g at 3.26 km/s"
scene: data/scenes/satellite.yaml
solver: impact
runs:
  default: {}
impact:
  t_end: 2.6 ms
  output_every: 20 us
  census: "2 mm, 5 mm, 10 mm, 20 mm, 50 mm"   # N(>= L_c) against time (docs/fragments.md)
  checkpoint_every: 100 us
