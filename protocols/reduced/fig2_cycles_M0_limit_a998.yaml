# Fig. 2 to the limit cycle at 25 rings with the 100-ring protocol's step (alpha = 0.998)
# and frames: protocols/100rings/fig2_cycles_M0.yaml at a quarter of the rings, so that the
# limit-cycle rule (2.5e-3 at 100 rings on 4 consecutive cycles; when run, the code scaled
# it to 5e-3 at 25 rings, which it no longer does) and the cycle-to-cycle pressure noise
# (analysis/pressure_noise.py) can be compared between the two sizes on one protocol
# (docs/reproduction.md, "The limit-cycle rule"). Seed 1: the preparation of every 25-ring M0 run. ~195 steps a cycle; minutes a
# cycle on one core.
name: fig2_cycles_M0_limit_a998_reduced
system: {parameter_set: M0, n_rings: 25, seed: 1}
initial: {packing_fraction: 0.68, temperature: 1.0, equilibration_time: 20.0}
step: {alpha: 0.998, remap: affine, ftol: 1.0e-7, minimizer: {max_iterations: 400000, fallback: cg}}
schedule:
  - until: {probes: [0.1, 0.11, 0.12, 0.13], tolerance: 2.5e-3, reference_rings: 100, consecutive: 4,
           max_cycles: 60}
    legs: [{to: 0.133}, {to: 0.09}]
output: {every: 0, densities: [0.106, 0.1317, 0.128, 0.123], turning_points: true, checkpoint_every: 10}
