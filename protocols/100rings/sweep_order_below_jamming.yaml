# Issue 18, item 1: does the order of a packing form before it jams? At 100 rings rho_J of
# M0 and K30 first compressions falls with the Voronoi defect content N_def at the jamming
# frame (Spearman -0.93 and -0.90; docs/reproduction.md, "Order at jamming goes with
# rho_J"), but a packing that jams late also takes more steps to order in. This sweep
# retakes the first compressions of sweep_jamming_buckling_seeds.yaml's M0 and K30 runs
# from their quenched states (--from, --at-step 0: same system, initial, step, so the same
# steps row for row) to 0.1005, below every one of their rho_J (0.1006-0.1086), with exact
# frames at the grid points nearest 0.090, 0.095 and 0.100: N_def there, at a common
# density, against each run's rho_J says whether the order comes first. The last step is a
# part step from the grid point below 0.1005 to 0.1005. ~5-15 min a run on one core.
#
#   openmm-rings sweep protocols/100rings/sweep_order_below_jamming.yaml --out runs/below_jamming/seeds \
#       --from docs/reproduction/live/seeds_100 --at-step 0
name: order_below_jamming_100rings
base:
  name: order_below_jamming_100rings
  system: {n_rings: 100}
  initial: {packing_fraction: 0.68, temperature: 1.0, equilibration_time: 20.0}
  step: {alpha: 0.998, remap: affine, ftol: 1.0e-7,
         minimizer: {max_iterations: 400000, fallback: cg}}
  schedule:
    - {to: 0.1005}
  output: {every: 0, turning_points: true, jamming_frames: true, checkpoint_every: 5,
           densities: [0.090, 0.095, 0.100]}
axes:
  seed: [1, 2, 3, 4, 5]
  system: [M0, K30]
retries: 1
cluster: {kind: local, workers: 1}
