# Issue 18, item 1: below_jamming_equilibrated_M0.yaml for K30: the first compression of
# the equilibrated K30 start (jamming_equilibrated_K30.yaml) retaken from that run's
# quenched state to 0.1005 with frames at the grid points nearest 0.090, 0.095 and 0.100.
#
#   openmm-rings run protocols/100rings/below_jamming_equilibrated_K30.yaml \
#       --out runs/below_jamming/equilibrated_K30 --from runs/equilibrated_K30 --at-step 0
name: below_jamming_equilibrated_K30_100rings
system: {parameter_set: K30, n_rings: 100}
initial: {packing_fraction: 0.68, temperature: 1.0, equilibration_time: 50.0,
          center_travel: 1.0, friction: 0.1, timestep: 0.01}
step: {alpha: 0.998, remap: affine, ftol: 1.0e-7,
       minimizer: {max_iterations: 400000, fallback: cg}}
schedule:
  - {to: 0.1005}
output: {every: 0, turning_points: true, jamming_frames: true, checkpoint_every: 5,
         densities: [0.090, 0.095, 0.100]}
