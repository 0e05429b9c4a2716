# The first compression of M0 to just past jamming (rho_J = 0.0959 at this size and seed),
# with a frame at every step, so that the contact network at rho_J can be counted with and
# without rattlers (jamming.csv). Its steps are those of fig1_compression_M0 and
# fig2_cycles_M0 up to 0.10.
# reduced size (25 rings, alpha = 0.99): about 10 min on one core.
name: fig1_compression_M0_jamming_reduced
system: {parameter_set: M0, n_rings: 25, seed: 1}
initial: {packing_fraction: 0.68, temperature: 1.0, equilibration_time: 20.0}
step: {alpha: 0.99, remap: affine, ftol: 1.0e-7, minimizer: {max_iterations: 400000, fallback: cg}}
schedule:
  - {to: 0.10}
output: {every: 1, turning_points: true, checkpoint_every: 25}
