# A sweep of tiny systems that finishes in minutes on a laptop: the three paper systems
# x two seeds, each compressed through jamming and cycled once.
#
#   openmm-rings sweep protocols/sweep-quick.yaml --out runs/sweep-quick --workers 2
name: sweep-quick
base:
  name: sweep-quick
  system: {n_rings: 9, mean_monomers: 24}
  initial: {equilibration_time: 5.0}
  step: {alpha: 0.99, remap: centers}
  schedule:
    - to: 0.40
    - repeat: 1
      legs: [{to: 0.34}, {to: 0.40}]
  output: {every: 0, turning_points: true, checkpoint_every: 10}
axes:
  system: [M0, K30, P30]
  seed: [1, 2]
retries: 2
cluster: {kind: local, workers: 2}
