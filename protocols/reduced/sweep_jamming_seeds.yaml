# Z_J over seeds: the first compression of each paper system at reduced size (25 rings,
# alpha = 0.99) to just past jamming, with a frame at every step, so that the contact
# network at rho_J can be counted with and without rattlers (jamming.csv of
# `openmm-rings analyze`). Seed 1 of each system is in the report's runs
# (fig1_compression_M0_jamming, fig4a_alternating_K30, fig4c_nested_P30: the same steps).
# About 20 min a run on one core; 6 runs on 2 workers, about 1 h.
#
#   openmm-rings sweep protocols/reduced/sweep_jamming_seeds.yaml --out runs/jamming_seeds
#   openmm-rings analyze runs/jamming_seeds/RUN          # for each run: jamming.csv
name: jamming_seeds_reduced
base:
  name: jamming_seeds_reduced
  system: {n_rings: 25}
  initial: {packing_fraction: 0.68, temperature: 1.0, equilibration_time: 20.0}
  step: {alpha: 0.99, remap: affine, ftol: 1.0e-7,
         minimizer: {max_iterations: 400000, fallback: cg}}
  schedule:
    - {to: 0.106}
  output: {every: 1, turning_points: true, checkpoint_every: 5}
axes:
  system: [M0, K30, P30]
  seed: [2, 3]
retries: 1
cluster: {kind: local, workers: 2}
