# Issue 18, item 1 applied: the first compression of the 100-ring M0 seed-1 start of
# sweep_jamming_buckling_seeds.yaml (same placement, step and output), prepared by 2-D
# Langevin dynamics at T = 1 until the ring centres have moved one ring diameter (rms,
# drift removed; ~31 sigma) instead of the reduced 20 tau (~0.03 diameter). Friction 0.1
# (the states sampled do not depend on it, the time to decorrelate does), dt 0.01 (BAOAB:
# mean energies per monomer within the 1.3 % by which two dt-0.005 runs of the 25-ring
# start differ, E_fene -0.02 %; docs/reproduction.md "Preparation"), checked every 50 tau.
# Cost: ~1e4-2e4 tau of dynamics, 1e6-2e6 steps: hours on one CPU core, minutes on a GPU.
# The dynamics run in segments of 1e5 steps, each stored in equilibration_checkpoint.npz:
# a stopped run resumes from its last segment (--resume), bit for bit on the CPU platform.
#
#   openmm-rings run protocols/100rings/jamming_equilibrated_M0.yaml --out runs/equilibrated_M0
#   openmm-rings run protocols/100rings/jamming_equilibrated_M0.yaml --out runs/equilibrated_M0 --resume
name: jamming_equilibrated_M0_100rings
system: {parameter_set: M0, n_rings: 100, seed: 1}
initial: {packing_fraction: 0.68, temperature: 1.0, equilibration_time: 50.0,
          center_travel: 1.0, friction: 0.1, timestep: 0.01}
step: {alpha: 0.998, remap: affine, ftol: 1.0e-7,
       minimizer: {max_iterations: 400000, fallback: cg}}
schedule:
  - {to: 0.125}
output: {every: 0, turning_points: true, jamming_frames: true, checkpoint_every: 5}
