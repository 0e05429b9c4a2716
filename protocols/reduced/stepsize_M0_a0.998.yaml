# Issue 18, item 2: the first compression of one 25-ring M0 start (seed 1, the start of
# fig1_compression_M0) through jamming to 0.115 with steps of alpha = 0.998, a frame at
# every step: rho_J, Z_J and P(rho) against the step size (docs/reproduction.md, "Step
# size"). The three alphas share the prepared and quenched start.
name: stepsize_M0_a0.998
system: {parameter_set: M0, n_rings: 25, seed: 1}
initial: {packing_fraction: 0.68, temperature: 1.0, equilibration_time: 20.0}
step: {alpha: 0.998, remap: affine, ftol: 1.0e-7, minimizer: {max_iterations: 400000, fallback: cg}}
schedule:
  - {to: 0.115}
output: {every: 1, turning_points: true, checkpoint_every: 10}
