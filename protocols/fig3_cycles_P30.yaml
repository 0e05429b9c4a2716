# Fig. 3f-k and Fig. 5i-l: P30 cycles between 0.085 and 0.125 until the limit cycle.
# full size (1000 rings of mean 100 monomers, alpha = 0.9995, as the paper).
name: fig3_cycles_P30
system: {parameter_set: P30, n_rings: 1000, seed: 1}
initial: {packing_fraction: 0.68, temperature: 1.0, equilibration_time: 100.0}
step: {alpha: 0.9995, remap: affine, ftol: 1.0e-7, minimizer: {max_iterations: 400000, fallback: cg}}
schedule:
  - until: {probes: [0.095, 0.105, 0.115, 0.12], tolerance: 2.5e-3, reference_rings: 100, consecutive: 4,
           max_cycles: 100}
    legs: [{to: 0.125}, {to: 0.085}]
output: {every: 0, densities: [0.093, 0.1237, 0.120, 0.115], turning_points: true, checkpoint_every: 50}
