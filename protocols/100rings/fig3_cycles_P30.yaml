# Issue 18, item 4: Fig. 3 (P30) at 100 rings (10,000 monomers): cycles between
# rho_m = 0.085 and rho_t = 0.125, as protocols/fig3_cycles_P30.yaml, for at least 10 cycles
# or until the limit-cycle rule stops it. Step, preparation and the rule's tolerance as
# protocols/100rings/fig2_cycles_M0.yaml, which says why (alpha = 0.998 from the step-size
# study; the rule's 2.5e-3 on 4 consecutive cycles, scaled by sqrt(100 / n) above 100
# rings, from the cycle-to-cycle noise measured on the M0 run: docs/reproduction.md,
# "The limit-cycle rule").
# Frames: the turning points (f_b, <dr^2>, dL^2 at rho_t), Fig. 5's densities and each step
# whose P crosses P_J (Z_J with and without rattlers on every compression).
# Cost on one core of the 2-core CPU machine (contact-damped trust-region step): ~30 min a
# cycle measured for M0 at 100 rings, so 10 cycles are ~5-6 h. Resumable with --resume.
#
#   openmm-rings run protocols/100rings/fig3_cycles_P30.yaml --out /work/runs/100rings_fig3_cycles_P30
name: fig3_cycles_P30_100rings
system: {parameter_set: P30, n_rings: 100, seed: 1}
initial: {packing_fraction: 0.68, temperature: 1.0, equilibration_time: 20.0}
step: {alpha: 0.998, remap: affine, ftol: 1.0e-7, minimizer: {max_iterations: 400000, fallback: cg}}
schedule:
  - until: {probes: [0.095, 0.105, 0.115, 0.12], tolerance: 2.5e-3, reference_rings: 100, consecutive: 4,
           max_cycles: 100}
    legs: [{to: 0.125}, {to: 0.085}]
output: {every: 0, densities: [0.093, 0.1237, 0.120, 0.115], turning_points: true,
         jamming_frames: true, checkpoint_every: 10}
