# Fig. 4d, f, h: P30 limit cycle at rho_1m = 0.120, then alternating overdrive (rho_2m =
# 0.140) and sub-cycles (rho_3m = 0.110), then the trained cycle again.
# reduced size (25 rings, alpha = 0.99, at most 2 training cycles): a 2-core machine.
name: fig4d_overdrive_subcycle_P30_reduced
system: {parameter_set: P30, n_rings: 25, seed: 1}
initial: {packing_fraction: 0.68, temperature: 1.0, equilibration_time: 20.0}
step: {alpha: 0.99, remap: affine, ftol: 1.0e-7, minimizer: {max_iterations: 400000, fallback: cg}}
schedule:
  - until: {probes: [0.095, 0.105, 0.115], tolerance: 2.5e-3, reference_rings: 100, max_cycles: 2}
    legs: [{to: 0.12}, {to: 0.085}]
  - repeat: 1
    legs: [{to: 0.14}, {to: 0.085}, {to: 0.11}, {to: 0.085}]
  - repeat: 1
    legs: [{to: 0.12}, {to: 0.085}]
output: {every: 1, turning_points: true, checkpoint_every: 25}
