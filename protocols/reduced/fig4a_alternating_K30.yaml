# Fig. 4a, e, g: K30 trained at rho_t = 0.108 < rho_b, then cycles alternating between
# rho_t and rho_r = 0.125 > rho_b.
# reduced size (25 rings, alpha = 0.99, at most 2 training cycles): a 2-core machine.
name: fig4a_alternating_K30_reduced
system: {parameter_set: K30, n_rings: 25, seed: 1}
initial: {packing_fraction: 0.68, temperature: 1.0, equilibration_time: 20.0}
step: {alpha: 0.99, remap: affine, ftol: 1.0e-7, minimizer: {max_iterations: 400000, fallback: cg}}
schedule:
  - until: {probes: [0.1, 0.105], tolerance: 2.5e-3, reference_rings: 100, max_cycles: 2}
    legs: [{to: 0.108}, {to: 0.09}]
  - repeat: 2
    legs: [{to: 0.108}, {to: 0.09}, {to: 0.125}, {to: 0.09}]
output: {every: 1, turning_points: true, checkpoint_every: 25}
