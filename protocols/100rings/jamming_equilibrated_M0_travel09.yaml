# Issue 18, item 1: jamming_equilibrated_M0.yaml with the travel target lowered to 0.9 ring
# diameters, for a fork of that run's preparation at a stored segment past 0.9 diameters
# (docs/reproduction/preparation/fork_equilibration.py): the fork goes on one interval
# (50 tau) from the source's state, quenches it and compresses it to 0.125, while the
# source equilibrates on to one diameter. Comparing the two first compressions says
# whether the last tenth of a diameter of travel still moves rho_J, Z_J and rho_b.
#
#   python docs/reproduction/preparation/fork_equilibration.py runs/equilibrated_M0 \
#       protocols/100rings/jamming_equilibrated_M0_travel09.yaml runs/equilibrated_M0_travel09
#   openmm-rings run protocols/100rings/jamming_equilibrated_M0_travel09.yaml \
#       --out runs/equilibrated_M0_travel09 --resume
#
# Run from scratch it is a protocol of its own (it stops at the first check past 0.9).
name: jamming_equilibrated_M0_travel09_100rings
system: {parameter_set: M0, n_rings: 100, seed: 1}
initial: {packing_fraction: 0.68, temperature: 1.0, equilibration_time: 50.0,
          center_travel: 0.9, friction: 0.1, timestep: 0.01}
step: {alpha: 0.998, remap: affine, ftol: 1.0e-7,
       minimizer: {max_iterations: 400000, fallback: cg}}
schedule:
  - {to: 0.125}
output: {every: 0, turning_points: true, jamming_frames: true, checkpoint_every: 5}
