name: step-minimizer-polish-auto
system:
  parameter_set: P30
  n_rings: 25
  mean_monomers: null
  mean_stiffness: null
  size_polydispersity: null
  stiffness_polydispersity: null
  seed: 1
initial:
  packing_fraction: 0.68
  density: null
  placement: random
  temperature: 1.0
  equilibration_time: 20.0
  timestep: 0.005
  friction: 1.0
  center_travel: 0.0
  max_equilibration_time: 100000.0
  platform: null
step:
  alpha: 0.99
  remap: affine
  ftol: 1.0e-07
  platform: null
  minimizer:
    method: fire
    polish: auto
    switch: null
    pair_list: null
    skin: 0.5
    segment: 8
    max_iterations: 400000
    refinements: 3
    fallback: cg
    max_solves: null
    certify_rtol: 1.0e-08
    lambda_min: true
    escapes: 3
    dt_start: 0.002
    dt_max: 0.02
    dt_min: null
    n_delay: 5
    f_inc: 1.1
    f_dec: 0.5
    alpha_start: 0.1
    f_alpha: 0.99
output:
  every: 0
  turning_points: true
  jamming_frames: true
  precise_frames: true
  checkpoint_every: 1
  densities: []
schedule:
- to: 0.09
