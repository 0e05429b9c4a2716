# Issue 18, item 5: Z_J at 100 rings (10,000 monomers) over 5 seeds of each paper system:
# the first compression, from the 20 tau preparation at packing 0.68 (rho ~ 0.087) to
# rho = 0.110, past the jamming densities seen so far (0.096-0.098 at 25 rings; the M0
# 100-ring run is still unjammed at 0.0998; the paper's 1,000 rings jam at 0.1059).
# alpha = 0.998 as the 100-ring cycles (docs/reproduction.md, "Step size"): ~60 steps.
# Frames: only the start, the end and each step whose pressure crosses P_J
# (output.jamming_frames), enough for jamming.csv (Z_J with and without rattlers) and
# small enough (~1.5 MB a run) to commit the run directories between sessions.
# Cost on one core of the 2-core CPU machine: ~1-3 h a run (touching steps cost 2,000-10,000
# solves of ~50 ms); 15 runs are ~30 core-hours: resume it session after session, or run
# it on a cluster (cluster: {kind: slurm, ...}).
#
#   openmm-rings sweep protocols/100rings/sweep_jamming_seeds.yaml --out /work/runs/jamming_100
#   openmm-rings analyze /work/runs/jamming_100      # analysis/aggregate.csv only; a run's jamming.csv: analyze RUN
name: jamming_seeds_100rings
base:
  name: jamming_seeds_100rings
  system: {n_rings: 100}
  initial: {packing_fraction: 0.68, temperature: 1.0, equilibration_time: 20.0}
  step: {alpha: 0.998, remap: affine, ftol: 1.0e-7,
         minimizer: {max_iterations: 400000, fallback: cg}}
  schedule:
    - {to: 0.110}
  output: {every: 0, turning_points: true, jamming_frames: true, checkpoint_every: 5}
axes:  # seed first: the runs go one seed of each system at a time
  seed: [1, 2, 3, 4, 5]
  system: [M0, K30, P30]
retries: 1
cluster: {kind: local, workers: 1}
