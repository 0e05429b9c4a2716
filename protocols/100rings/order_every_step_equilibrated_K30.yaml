# Issue 18, item 1: order_every_step_K30_seed5.yaml for an equilibrated K30 start
# (jamming_equilibrated_K30.yaml): its first compression
# retaken from the run's quenched state (--from, --at-step 0: the same steps row for row)
# to 0.1045, one step past its rho_J (0.1039), with a frame at every step, to see whether
# the defects it loses between 0.0998 and rho_J go before the jamming step or with it.
# ~6 min on one core.
#
#   openmm-rings run protocols/100rings/order_every_step_equilibrated_K30.yaml \
#       --out runs/below_jamming/every_step_equilibrated_K30 \
#       --from runs/equilibrated_K30 --at-step 0
name: order_every_step_equilibrated_K30_100rings
system: {parameter_set: K30, n_rings: 100}
initial: {packing_fraction: 0.68, temperature: 1.0, equilibration_time: 50.0,
          center_travel: 1.0, friction: 0.1, timestep: 0.01}
step: {alpha: 0.998, remap: affine, ftol: 1.0e-7,
       minimizer: {max_iterations: 400000, fallback: cg}}
schedule:
  - {to: 0.1045}
output: {every: 1, turning_points: true, jamming_frames: true, checkpoint_every: 5}
