# Fig. 2 to the limit cycle: fig2_cycles_M0 with the cap on cycles raised from 2 to 60, so
# that the until rule (P at four densities changes by less than 2.5e-3 between cycles, on 4
# consecutive cycles; the 100-ring tolerance is not loosened at 25 rings) ends it.
# reduced size (25 rings, alpha = 0.99), about 20 min per cycle on one core after the first:
# many hours, over several sessions. Its first two cycles are fig2_cycles_M0's, so start
# it from that run: openmm-rings run THIS --out DIR --from runs/reduced/fig2_cycles_M0
name: fig2_cycles_M0_limit_reduced
system: {parameter_set: M0, n_rings: 25, seed: 1}
initial: {packing_fraction: 0.68, temperature: 1.0, equilibration_time: 20.0}
step: {alpha: 0.99, remap: affine, ftol: 1.0e-7, minimizer: {max_iterations: 400000, fallback: cg}}
schedule:
  - until: {probes: [0.1, 0.11, 0.12, 0.13], tolerance: 2.5e-3, reference_rings: 100, consecutive: 4,
           max_cycles: 60}
    legs: [{to: 0.133}, {to: 0.09}]
output: {every: 0, densities: [0.106, 0.1317, 0.128, 0.123], turning_points: true, checkpoint_every: 25}
