# Fig. 4d, f, h: P30 limit cycle at rho_1m = 0.120, then alternating overdrive (rho_2m =
# 0.140) and sub-cycles (rho_3m = 0.110), then the trained cycle again.
# full size (1000 rings of mean 100 monomers, alpha = 0.9995, as the paper).
name: fig4d_overdrive_subcycle_P30
system: {parameter_set: P30, n_rings: 1000, seed: 1}
initial: {packing_fraction: 0.68, temperature: 1.0, equilibration_time: 100.0}
step: {alpha: 0.9995, remap: affine, ftol: 1.0e-7, minimizer: {max_iterations: 400000, fallback: cg}}
schedule:
  - until: {probes: [0.095, 0.105, 0.115], tolerance: 2.5e-3, reference_rings: 100, consecutive: 4,
           max_cycles: 100}
    legs: [{to: 0.12}, {to: 0.085}]
  - repeat: 5
    legs: [{to: 0.14}, {to: 0.085}, {to: 0.11}, {to: 0.085}]
  - repeat: 5
    legs: [{to: 0.12}, {to: 0.085}]
output: {every: 10, turning_points: true, checkpoint_every: 50}
