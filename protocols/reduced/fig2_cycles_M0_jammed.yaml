# Fig. 2f: M0 cycles that never unjam, rho_m = 0.108 > rho_J, for the slower defect
# annealing.
# reduced size (25 rings, alpha = 0.99, at most 2 training cycles): a 2-core machine.
name: fig2_cycles_M0_jammed_reduced
system: {parameter_set: M0, n_rings: 25, seed: 1}
initial: {packing_fraction: 0.68, temperature: 1.0, equilibration_time: 20.0}
step: {alpha: 0.99, remap: affine, ftol: 1.0e-7, minimizer: {max_iterations: 400000, fallback: cg}}
schedule:
  - {to: 0.108}
  - until: {probes: [0.11, 0.12, 0.13], tolerance: 2.5e-3, reference_rings: 100, max_cycles: 2}
    legs: [{to: 0.133}, {to: 0.108}]
output: {every: 0, densities: [0.110, 0.1317], turning_points: true, checkpoint_every: 25}
