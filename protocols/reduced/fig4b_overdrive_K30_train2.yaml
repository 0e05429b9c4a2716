# Fig. 4b with two training cycles: K30 trained twice at rho_t = 0.125 > rho_b, overdriven
# once to rho_r = 0.150, then cycled at rho_t again. Tests whether the memory that one
# training cycle did not keep (fig4b_overdrive_K30) survives with longer training.
# reduced size (25 rings, alpha = 0.99): about 2-2.5 h on one core of a 2-core machine.
name: fig4b_overdrive_K30_train2_reduced
system: {parameter_set: K30, n_rings: 25, seed: 1}
initial: {packing_fraction: 0.68, temperature: 1.0, equilibration_time: 20.0}
step: {alpha: 0.99, remap: affine, ftol: 1.0e-7, minimizer: {max_iterations: 400000, fallback: cg}}
schedule:
  - repeat: 2
    legs: [{to: 0.125}, {to: 0.09}]
  - {to: 0.15}
  - {to: 0.09}
  - repeat: 1
    legs: [{to: 0.125}, {to: 0.09}]
output: {every: 1, turning_points: true, checkpoint_every: 25}
