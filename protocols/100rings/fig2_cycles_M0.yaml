# Issue 18, item 3: Fig. 2 at 100 rings (10,000 monomers): M0 cycles between
# rho_m = 0.090 (below rho_J) and rho_t = 0.133 until the limit-cycle rule stops them.
# Step alpha = 0.998: the coarsest of 0.99 / 0.998 / 0.9995 whose first compression of one
# 25-ring start agrees with 0.9995's (docs/reproduction.md, "Step size").
# Limit cycle (docs/reproduction.md, "The limit-cycle rule"): P at the 8 probes (4 densities,
# both legs) changes by less than the tolerance on 4 consecutive cycles. The asymptotic
# cycle is not an exact repeat (the paper's f_b 0.1-0.6 % and dL^2 > 0): each cycle holds
# rearrangements whose number grows as n and each moves P by ~1/n, so the change falls as
# 1/sqrt(n) and the tolerance, 2.5e-3 at 100 rings, scales as sqrt(100 / n_rings) above
# 100 rings (reference_rings; not loosened below: at 25 rings the change is collective). Measured at 100 rings: after the defect count settles (cycle 8) P at the
# probes moves by 4.8e-4 to 2.2e-3 a cycle, median 1.4e-3; the 1e-4 first used here (one
# rearrangement) was never met. 4 consecutive cycles, because quiet single cycles occur in
# the transient (cycle 6: 9e-4, while the defects still annealed); with 4 the stopping
# cycle (12-13) is the same for any tolerance from 1.5e-3 to 5e-3.
# Preparation: 20 tau of Langevin dynamics, as the reduced protocols; the ring centres
# then move ~0.03 diameter (equilibration.json). One diameter takes ~1e4 tau at this
# packing (measured at 25 rings: 0.43 diameters after 2,100 tau, subdiffusive), hours on
# 2 cores at 100 rings; on a GPU set initial.center_travel: 1.0.
# Cost on 2 CPU cores (trust-region step): ~5-40 s per jammed step, minutes per touching
# step; ~195 steps per cycle. Resumable: keep the run directory and use --resume.
name: fig2_cycles_M0_100rings
system: {parameter_set: M0, n_rings: 100, seed: 1}
initial: {packing_fraction: 0.68, temperature: 1.0, equilibration_time: 20.0}
step: {alpha: 0.998, remap: affine, ftol: 1.0e-7, minimizer: {max_iterations: 400000, fallback: cg}}
schedule:
  - until: {probes: [0.1, 0.11, 0.12, 0.13], tolerance: 2.5e-3, reference_rings: 100, consecutive: 4,
           max_cycles: 100}
    legs: [{to: 0.133}, {to: 0.09}]
output: {every: 0, densities: [0.106, 0.1317, 0.128, 0.123], turning_points: true, checkpoint_every: 10}
