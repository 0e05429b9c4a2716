# Fig. 4a, e, g: K30 trained at rho_t = 0.108 < rho_b, then cycles alternating between
# rho_t and rho_r = 0.125 > rho_b.
# full size (1000 rings of mean 100 monomers, alpha = 0.9995, as the paper).
name: fig4a_alternating_K30
system: {parameter_set: K30, n_rings: 1000, seed: 1}
initial: {packing_fraction: 0.68, temperature: 1.0, equilibration_time: 100.0}
step: {alpha: 0.9995, remap: affine, ftol: 1.0e-7, minimizer: {max_iterations: 400000, fallback: cg}}
schedule:
  - until: {probes: [0.1, 0.105], tolerance: 2.5e-3, reference_rings: 100, consecutive: 4,
           max_cycles: 100}
    legs: [{to: 0.108}, {to: 0.09}]
  - repeat: 10
    legs: [{to: 0.108}, {to: 0.09}, {to: 0.125}, {to: 0.09}]
output: {every: 10, turning_points: true, checkpoint_every: 50}
