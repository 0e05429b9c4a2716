# Issue 18, item 1: in K30 does the order that goes with a high rho_J form before jamming?
# K30 seed 5 (sweep_jamming_buckling_seeds.yaml) has the highest rho_J of the K30 starts
# (0.1086, step 56) and N_def 17 at rho 0.0998 like the others (17-23), then 6 at rho_J:
# it loses 11 defects in its 21 unjammed steps after 0.0998. Frames at every step say
# whether that ordering runs ahead of jamming (N_def already low while P = 0, as in M0)
# or comes with the jamming step. The first compression retaken from the run's quenched
# state (--from, --at-step 0: the same steps row for row) to 0.1090, one step past rho_J.
# ~12 min on one core.
#
#   openmm-rings run protocols/100rings/order_every_step_K30_seed5.yaml \
#       --out runs/below_jamming/every_step_K30_seed-5 \
#       --from docs/reproduction/live/seeds_100/seed-5_system-K30 --at-step 0
name: order_every_step_K30_seed5_100rings
system: {parameter_set: K30, n_rings: 100, seed: 5}
initial: {packing_fraction: 0.68, temperature: 1.0, equilibration_time: 20.0}
step: {alpha: 0.998, remap: affine, ftol: 1.0e-7,
       minimizer: {max_iterations: 400000, fallback: cg}}
schedule:
  - {to: 0.1090}
output: {every: 1, turning_points: true, jamming_frames: true, checkpoint_every: 5}
