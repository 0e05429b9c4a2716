# Fig. 1: quasistatic compression of K30 from the unjammed state through jamming and
# buckling.
# reduced size (25 rings, alpha = 0.99, at most 2 training cycles): a 2-core machine.
name: fig1_compression_K30_reduced
system: {parameter_set: K30, n_rings: 25, seed: 1}
initial: {packing_fraction: 0.68, temperature: 1.0, equilibration_time: 20.0}
step: {alpha: 0.99, remap: affine, ftol: 1.0e-7, minimizer: {max_iterations: 400000, fallback: cg}}
schedule:
  - {to: 0.15}
output: {every: 10, turning_points: true, checkpoint_every: 25}
