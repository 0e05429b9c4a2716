# Fig. 2a-e, g-j: M0 cycles between rho_m = 0.090 (below rho_J) and rho_t = 0.133, until P
# at four densities stops changing.
# reduced size (25 rings, alpha = 0.99, at most 2 training cycles): a 2-core machine.
name: fig2_cycles_M0_reduced
system: {parameter_set: M0, n_rings: 25, seed: 1}
initial: {packing_fraction: 0.68, temperature: 1.0, equilibration_time: 20.0}
step: {alpha: 0.99, remap: affine, ftol: 1.0e-7, minimizer: {max_iterations: 400000, fallback: cg}}
schedule:
  - until: {probes: [0.1, 0.11, 0.12, 0.13], tolerance: 2.5e-3, reference_rings: 100, max_cycles: 2}
    legs: [{to: 0.133}, {to: 0.09}]
output: {every: 0, densities: [0.106, 0.1317, 0.128, 0.123], turning_points: true, checkpoint_every: 25}
