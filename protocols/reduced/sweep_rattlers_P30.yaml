# Who P30's rattlers are at 25 rings: the first compression of fig4c_nested_P30 (seed 1,
# the same system, preparation and steps) to just past jamming (step 6, rho_J = 0.0873),
# once with the default step and once with FIRE alone (polish: none), keeping the frame
# at each jamming onset; analysis/rattler_sizes.py then lists the rattlers' ring sizes
# (docs/reproduction.md, "Where we differ" item 1). The default run takes about 30 s,
# the FIRE one about 25 min on one core.
#
#   openmm-rings sweep protocols/reduced/sweep_rattlers_P30.yaml --out runs/rattlers_25
#   for r in runs/rattlers_25/step-*; do openmm-rings analyze $r; done   # jamming.csv
name: rattlers_P30_reduced
base:
  name: rattlers_P30_reduced
  system: {parameter_set: P30, n_rings: 25, seed: 1}
  initial: {packing_fraction: 0.68, temperature: 1.0, equilibration_time: 20.0}
  step: {alpha: 0.99, remap: affine, ftol: 1.0e-7,
         minimizer: {max_iterations: 400000, fallback: cg}}
  schedule:
    - {to: 0.09}
  output: {every: 0, turning_points: true, jamming_frames: true, checkpoint_every: 1}
axes:
  step.minimizer.polish: [auto, none]
retries: 1
cluster: {kind: local, workers: 2}
