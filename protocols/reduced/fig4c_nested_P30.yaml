# Fig. 4c: P30 trained between 0.085 and rho_t = 0.120, then a nested return-point loop:
# reversal at rho_m2 = 0.098 < rho_b, rho_t2 = 0.110 < rho_t, rho_m3 = 0.103 > rho_m2, and
# back to the primary cycle.
# reduced size (25 rings, alpha = 0.99, at most 2 training cycles): a 2-core machine.
name: fig4c_nested_P30_reduced
system: {parameter_set: P30, n_rings: 25, seed: 1}
initial: {packing_fraction: 0.68, temperature: 1.0, equilibration_time: 20.0}
step: {alpha: 0.99, remap: affine, ftol: 1.0e-7, minimizer: {max_iterations: 400000, fallback: cg}}
schedule:
  - until: {probes: [0.095, 0.105, 0.115], tolerance: 2.5e-3, reference_rings: 100, max_cycles: 2}
    legs: [{to: 0.12}, {to: 0.085}]
  - {to: 0.12}
  - {to: 0.098}
  - {to: 0.11}
  - {to: 0.103}
  - {to: 0.12}
  - {to: 0.085}
  - repeat: 1
    legs: [{to: 0.12}, {to: 0.085}]
output: {every: 1, turning_points: true, checkpoint_every: 25}
