# Issue 18, item 1: does the order of an M0 packing form before it jams? The first
# compression of an equilibrated 100-ring M0 start (jamming_equilibrated_M0.yaml, or seed 2
# of sweep_jamming_equilibrated_seeds.yaml: without system.seed a fork takes its source's)
# retaken from that run's quenched state to 0.1005, below every M0 and K30 rho_J at 100
# rings (0.1006-0.1086), with exact frames at the grid points nearest 0.090, 0.095 and
# 0.100. Same minimizer and step as the source, so the same steps (observables.csv equal
# row for row); only the frames are new. A few minutes on one core.
#
#   openmm-rings run protocols/100rings/below_jamming_equilibrated_M0.yaml \
#       --out runs/below_jamming/equilibrated_M0 --from runs/equilibrated_M0 --at-step 0
name: below_jamming_equilibrated_M0_100rings
system: {parameter_set: M0, n_rings: 100}
initial: {packing_fraction: 0.68, temperature: 1.0, equilibration_time: 50.0,
          center_travel: 1.0, friction: 0.1, timestep: 0.01}
step: {alpha: 0.998, remap: affine, ftol: 1.0e-7,
       minimizer: {max_iterations: 400000, fallback: cg}}
schedule:
  - {to: 0.1005}
output: {every: 0, turning_points: true, jamming_frames: true, checkpoint_every: 5,
         densities: [0.090, 0.095, 0.100]}
