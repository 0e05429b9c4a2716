# Issue 18, item 5: Z_J, rho_J and rho_b at 100 rings (10,000 monomers) over 5 seeds of each
# paper system: the first compression from the 20 tau preparation at packing 0.68 to
# rho = 0.125. sweep_jamming_seeds.yaml stops at 0.110, past every jamming density but
# before buckling (the 100-ring M0 B maximum is at 0.1153, its chi_a maximum at 0.117), so
# it gives rho_J and Z_J but not rho_b; this sweep is the same to 0.110 (same system,
# initial, step and output sections, so the same steps 0-59) and goes on to 0.125.
# alpha = 0.998 as the 100-ring cycles (docs/reproduction.md, "Step size"): ~92 steps.
# Frames: the start, the end and each step whose pressure crosses P_J (jamming.csv: Z_J
# with and without rattlers), ~1.5 MB a run, committed between sessions.
# Runs of sweep_jamming_seeds.yaml need not be redone: with --from, each run starts as a
# fork of the same-named run there (at its last shared step that ends a checkpoint
# interval and has an exact frame: a jamming frame at a multiple of 5, else step 0, which
# keeps its preparation) and continues it bit for bit. Cost on one core of the 2-core CPU
# machine: ~40-60 min a run from the start.
#
#   openmm-rings sweep protocols/100rings/sweep_jamming_buckling_seeds.yaml --out /work/runs/seeds_100 \
#       --from /work/runs/jamming_100
#   openmm-rings analyze /work/runs/seeds_100     # analysis/aggregate.csv only; a run's jamming.csv: analyze RUN
name: jamming_buckling_seeds_100rings
base:
  name: jamming_seeds_100rings
  system: {n_rings: 100}
  initial: {packing_fraction: 0.68, temperature: 1.0, equilibration_time: 20.0}
  step: {alpha: 0.998, remap: affine, ftol: 1.0e-7,
         minimizer: {max_iterations: 400000, fallback: cg}}
  schedule:
    - {to: 0.125}
  output: {every: 0, turning_points: true, jamming_frames: true, checkpoint_every: 5}
axes:
  seed: [1, 2, 3, 4, 5]
  system: [M0, K30, P30]
retries: 1
cluster: {kind: local, workers: 1}
