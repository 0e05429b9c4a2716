# Fig. 2a-e, g-j: M0 cycles between rho_m = 0.090 (below rho_J) and rho_t = 0.133, until P
# at four densities stops changing.
# full size (1000 rings of mean 100 monomers, alpha = 0.9995, as the paper).
name: fig2_cycles_M0
system: {parameter_set: M0, n_rings: 1000, seed: 1}
initial: {packing_fraction: 0.68, temperature: 1.0, equilibration_time: 100.0}
step: {alpha: 0.9995, remap: affine, ftol: 1.0e-7, minimizer: {max_iterations: 400000, fallback: cg}}
schedule:
  - until: {probes: [0.1, 0.11, 0.12, 0.13], tolerance: 2.5e-3, reference_rings: 100, consecutive: 4,
           max_cycles: 100}
    legs: [{to: 0.133}, {to: 0.09}]
output: {every: 0, densities: [0.106, 0.1317, 0.128, 0.123], turning_points: true, checkpoint_every: 50}
