# Issue 18, item 1: below_jamming_equilibrated_M0.yaml for the 0.95-diameter start
# (jamming_equilibrated_M0_travel09.yaml: its travel target 0.9), retaken from that run's
# quenched state to 0.1005 with frames at the grid points nearest 0.090, 0.095 and 0.100.
#
#   openmm-rings run protocols/100rings/below_jamming_equilibrated_M0_travel09.yaml \
#       --out runs/below_jamming/equilibrated_M0_travel09 --from runs/equilibrated_M0_travel09 --at-step 0
name: below_jamming_equilibrated_M0_travel09_100rings
system: {parameter_set: M0, n_rings: 100}
initial: {packing_fraction: 0.68, temperature: 1.0, equilibration_time: 50.0,
          center_travel: 0.9, friction: 0.1, timestep: 0.01}
step: {alpha: 0.998, remap: affine, ftol: 1.0e-7,
       minimizer: {max_iterations: 400000, fallback: cg}}
schedule:
  - {to: 0.1005}
output: {every: 0, turning_points: true, jamming_frames: true, checkpoint_every: 5,
         densities: [0.090, 0.095, 0.100]}
