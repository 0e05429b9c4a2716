# Fig. 3f-k and Fig. 5i-l: P30 cycles between 0.085 and 0.125 until the limit cycle.
# reduced size (25 rings, alpha = 0.99, at most 2 training cycles): a 2-core machine.
name: fig3_cycles_P30_reduced
system: {parameter_set: P30, n_rings: 25, seed: 1}
initial: {packing_fraction: 0.68, temperature: 1.0, equilibration_time: 20.0}
step: {alpha: 0.99, remap: affine, ftol: 1.0e-7, minimizer: {max_iterations: 400000, fallback: cg}}
schedule:
  - until: {probes: [0.095, 0.105, 0.115, 0.12], tolerance: 2.5e-3, reference_rings: 100, max_cycles: 2}
    legs: [{to: 0.125}, {to: 0.085}]
output: {every: 0, densities: [0.093, 0.1237, 0.120, 0.115], turning_points: true, checkpoint_every: 25}
