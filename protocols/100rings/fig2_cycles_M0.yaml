# Issue 18, item 3: Fig. 2 at 100 rings (10,000 monomers): M0 cycles between
# rho_m = 0.090 (below rho_J) and rho_t = 0.133 until the limit-cycle rule stops them.
# Step alpha = 0.998: the coarsest of 0.99 / 0.998 / 0.9995 whose first compression of one
# 25-ring start agrees with 0.9995's (docs/reproduction.md, "Step size").
# Tolerance: the rule must see a single rearrangement. One rearrangement among n rings
# moves P at a probe by about c P / n (it relaxes O(1) rings; c ~ 1-3 measured at 25 rings,
# where one moved P by 5-10 %), so the tolerance must scale as 1 / n; the rounding floor
# (|F| < 1e-7) is ~1e-9 in P. At 100 rings and P ~ 0.02-0.05 at the probes one event
# moves P by ~5e-4-1e-3: 1e-4 keeps a factor 5-10 below it (at the paper's 1000 rings the
# same reasoning asks for ~1e-5).
# Preparation: 20 tau of Langevin dynamics, as the reduced protocols; the ring centres
# then move ~0.1 diameter (equilibration.json). One diameter takes ~1e4 tau at this
# packing (measured at 25 rings: 0.43 diameters after 2,100 tau, subdiffusive), hours on
# 2 cores at 100 rings; on a GPU set initial.center_travel: 1.0.
# Cost on 2 CPU cores (trust-region step): ~5-40 s per jammed step, minutes per touching
# step; ~195 steps per cycle. Resumable: keep the run directory and use --resume.
name: fig2_cycles_M0_100rings
system: {parameter_set: M0, n_rings: 100, seed: 1}
initial: {packing_fraction: 0.68, temperature: 1.0, equilibration_time: 20.0}
step: {alpha: 0.998, remap: affine, ftol: 1.0e-7, minimizer: {max_iterations: 400000, fallback: cg}}
schedule:
  - until: {probes: [0.1, 0.11, 0.12, 0.13], tolerance: 1.0e-4, max_cycles: 100}
    legs: [{to: 0.133}, {to: 0.09}]
output: {every: 0, densities: [0.106, 0.1317, 0.128, 0.123], turning_points: true, checkpoint_every: 10}
