# The held-back steps of benchmarks/bench_second_order.py: 25 M0 rings of 100 monomers
# (seed 1, as protocols/reduced/fig1_compression_M0_jamming.yaml) compressed by steps of
# alpha = 0.99 with ring centres remapped (unjammed steps then cost nothing), from the quench
# through jamming and buckling to 0.112, a frame at every step. The benchmark replays each
# step from the previous frame with affine remapping, as the paper's protocol does.
name: chain_M0_25x100
system: {parameter_set: M0, n_rings: 25, seed: 1}
initial: {packing_fraction: 0.68, temperature: 1.0, equilibration_time: 20.0}
step: {alpha: 0.99, remap: centers, ftol: 1.0e-7, minimizer: {max_iterations: 400000, fallback: cg}}
schedule:
  - {to: 0.112}
output: {every: 1, turning_points: true, checkpoint_every: 1}
