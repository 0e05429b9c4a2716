# Fig. 1: quasistatic compression of P30 from the unjammed state through jamming and
# buckling.
# full size (1000 rings of mean 100 monomers, alpha = 0.9995, as the paper).
name: fig1_compression_P30
system: {parameter_set: P30, n_rings: 1000, seed: 1}
initial: {packing_fraction: 0.68, temperature: 1.0, equilibration_time: 100.0}
step: {alpha: 0.9995, remap: affine, ftol: 1.0e-7, minimizer: {max_iterations: 400000, fallback: cg}}
schedule:
  - {to: 0.15}
output: {every: 20, turning_points: true, checkpoint_every: 50}
