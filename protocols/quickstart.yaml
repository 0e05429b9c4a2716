# Quickstart: a small monodisperse assembly (16 rings of 32 monomers, system M0) compressed
# from the unjammed state through jamming (rho_J ~ 0.29: 0.293 on the Reference platform,
# which a 512-monomer run takes by default; 0.284 on OpenCL, 0.287 with seed 2) into the
# buckling regime, then two full decompression-compression cycles. A few minutes on 2 cores.
#
# Run it:      openmm-rings run protocols/quickstart.yaml --out runs/quickstart
# Analyse it:  openmm-rings analyze runs/quickstart
name: quickstart
system: {parameter_set: M0, n_rings: 16, mean_monomers: 32, seed: 1}
initial: {packing_fraction: 0.68, temperature: 1.0, equilibration_time: 20.0}
# alpha 0.995 is ten times the paper's step (0.9995), to keep the demo short. Ring centres
# are remapped (shapes kept), so unjammed steps start at their minimum.
step: {alpha: 0.995, remap: centers, ftol: 1.0e-7}
schedule:
  - to: 0.31
  - repeat: 2
    legs: [{to: 0.25}, {to: 0.31}]
output: {every: 5, densities: [0.27, 0.30], turning_points: true, checkpoint_every: 20}
