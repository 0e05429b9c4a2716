# Issue 18, item 1 applied to a polydisperse system: the first compression of the 100-ring
# P30 seed-1 start of sweep_jamming_buckling_seeds.yaml (same placement, step and output),
# prepared by 2-D Langevin dynamics at T = 1 until the ring centres have moved one ring
# diameter (rms, drift removed) instead of the reduced 20 tau. Two monodisperse M0 starts
# prepared so (0.95 and 1.01 diameters along one trajectory) jam at rho_J 0.1081 and 0.1039
# with Z_J 4.06 and 3.32 (docs/reproduction.md, "Preparation"), the first with a partly
# triangular order; P30's ring sizes differ (30 % polydisperse), so this run says what an
# equilibrated start does to rho_J and Z_J without that order. Friction 0.1,
# dt 0.01 and the check every 50 tau as jamming_equilibrated_M0.yaml. Cost: ~1e4 tau of
# dynamics, hours on one CPU core (resumable from its segments of 1e5 steps), minutes on
# a GPU; then ~1 h of steps.
#
#   openmm-rings run protocols/100rings/jamming_equilibrated_P30.yaml --out runs/equilibrated_P30
#   openmm-rings run protocols/100rings/jamming_equilibrated_P30.yaml --out runs/equilibrated_P30 --resume
name: jamming_equilibrated_P30_100rings
system: {parameter_set: P30, n_rings: 100, seed: 1}
initial: {packing_fraction: 0.68, temperature: 1.0, equilibration_time: 50.0,
          center_travel: 1.0, friction: 0.1, timestep: 0.01}
step: {alpha: 0.998, remap: affine, ftol: 1.0e-7,
       minimizer: {max_iterations: 400000, fallback: cg}}
schedule:
  - {to: 0.125}
output: {every: 0, turning_points: true, jamming_frames: true, checkpoint_every: 5}
