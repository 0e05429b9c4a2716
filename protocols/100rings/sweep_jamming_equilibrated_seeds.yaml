# Issue 18, item 1: the first compressions of sweep_jamming_buckling_seeds.yaml's M0 seeds
# 2-5 (same system, placement, step and output) from starts equilibrated until the ring
# centres moved one ring diameter, as jamming_equilibrated_M0.yaml does for seed 1. Two
# equilibrated starts of seed 1 (0.95 and 1.01 diameters along one trajectory) jam at
# rho_J 0.1081 and 0.1039 with Z_J 4.06 and 3.32, against 0.1026 +- 0.0013 and 3.21 +- 0.20
# over the five 20 tau seeds (docs/reproduction.md, "Preparation"): only several
# independent equilibrated starts measure the preparation's mean effect. ~1.3e4 tau of
# dynamics a run (~4 h on one CPU core, resumable from its segments; minutes on a GPU),
# then ~10 min of steps.
#
#   openmm-rings sweep protocols/100rings/sweep_jamming_equilibrated_seeds.yaml --out runs/equilibrated_seeds
#   (rerun the same line to resume: finished runs are skipped, stopped ones resume)
name: jamming_equilibrated_seeds_100rings
base:
  name: jamming_equilibrated_seeds_100rings
  system: {n_rings: 100, parameter_set: M0}
  initial: {packing_fraction: 0.68, temperature: 1.0, equilibration_time: 50.0,
            center_travel: 1.0, friction: 0.1, timestep: 0.01}
  step: {alpha: 0.998, remap: affine, ftol: 1.0e-7,
         minimizer: {max_iterations: 400000, fallback: cg}}
  schedule:
    - {to: 0.125}
  output: {every: 0, turning_points: true, jamming_frames: true, checkpoint_every: 5}
axes:
  seed: [2, 3, 4, 5]
retries: 1
cluster: {kind: local, workers: 1}
