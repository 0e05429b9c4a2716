# Fig. 4b: K30 trained at rho_t = 0.125 > rho_b, overdriven once to rho_r = 0.150, then
# cycled at rho_t again.
# full size (1000 rings of mean 100 monomers, alpha = 0.9995, as the paper).
name: fig4b_overdrive_K30
system: {parameter_set: K30, n_rings: 1000, seed: 1}
initial: {packing_fraction: 0.68, temperature: 1.0, equilibration_time: 100.0}
step: {alpha: 0.9995, remap: affine, ftol: 1.0e-7, minimizer: {max_iterations: 400000, fallback: cg}}
schedule:
  - until: {probes: [0.1, 0.11, 0.12], tolerance: 2.5e-3, reference_rings: 100, consecutive: 4,
           max_cycles: 100}
    legs: [{to: 0.125}, {to: 0.09}]
  - {to: 0.15}
  - {to: 0.09}
  - repeat: 5
    legs: [{to: 0.125}, {to: 0.09}]
output: {every: 10, turning_points: true, checkpoint_every: 50}
