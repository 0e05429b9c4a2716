# Issue 18, item 6: minimizer dependence at 100 rings. The first compression of the
# seed-1 starts of M0, K30 and P30 (the same preparation as sweep_jamming_seeds.yaml's
# seed-1 runs: same system, seed and initial section) with FIRE alone: no second-order
# stage (polish: none), FIRE 2.0 to |F| < 1e-7 on the platform chosen at run time, then
# the Hessian certificate as for every step; no fallback (a step that spends the budget
# is recorded unconverged). Beside it: the default step (the seed sweep's
# seed-1 runs) and LAMMPS cg (benchmarks/lammps_crosscheck.py on those runs), side by side
# with analysis/first_compressions.py (docs/reproduction.md, "Where we differ" item 8).
# Cost: FIRE takes 5,000-200,000 iterations a step at this size (FINDINGS.md), hours a run
# on one CPU core; on a GPU (CUDA, double precision) far less. Resumable: rerun the same
# command and finished runs are skipped, stopped ones resume from their checkpoints
# (one a step: near jamming a FIRE step can take an hour on one core).
#
#   openmm-rings sweep protocols/100rings/sweep_minimizer_fire.yaml --out /work/runs/fire_100
name: minimizer_fire_100rings
base:
  name: minimizer_fire_100rings
  system: {n_rings: 100, seed: 1}
  initial: {packing_fraction: 0.68, temperature: 1.0, equilibration_time: 20.0}
  step: {alpha: 0.998, remap: affine, ftol: 1.0e-7,
         minimizer: {method: fire, polish: none, max_iterations: 1000000}}
  schedule:
    - {to: 0.110}
  output: {every: 0, turning_points: true, jamming_frames: true, checkpoint_every: 1}
axes:
  system: [M0, K30, P30]
retries: 1
cluster: {kind: local, workers: 1}
