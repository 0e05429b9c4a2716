# Fig. 4c: P30 trained between 0.085 and rho_t = 0.120, then a nested return-point loop:
# reversal at rho_m2 = 0.098 < rho_b, rho_t2 = 0.110 < rho_t, rho_m3 = 0.103 > rho_m2, and
# back to the primary cycle.
# full size (1000 rings of mean 100 monomers, alpha = 0.9995, as the paper).
name: fig4c_nested_P30
system: {parameter_set: P30, n_rings: 1000, seed: 1}
initial: {packing_fraction: 0.68, temperature: 1.0, equilibration_time: 100.0}
step: {alpha: 0.9995, remap: affine, ftol: 1.0e-7, minimizer: {max_iterations: 400000, fallback: cg}}
schedule:
  - until: {probes: [0.095, 0.105, 0.115], tolerance: 2.5e-3, reference_rings: 100, consecutive: 4,
           max_cycles: 100}
    legs: [{to: 0.12}, {to: 0.085}]
  - {to: 0.12}
  - {to: 0.098}
  - {to: 0.11}
  - {to: 0.103}
  - {to: 0.12}
  - {to: 0.085}
  - repeat: 5
    legs: [{to: 0.12}, {to: 0.085}]
output: {every: 10, turning_points: true, checkpoint_every: 50}
