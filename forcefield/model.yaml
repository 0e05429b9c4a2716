# Constants of the ring model (SPEC section 1), reduced Lennard-Jones units.
# WCA between ALL monomer pairs (no exclusions), FENE between bonded neighbours,
# cosine bending K (1 + cos theta) at every consecutive triple of a ring.
epsilon: 1.0          # WCA energy scale
sigma: 1.0            # monomer diameter, unit of length
fene_k: 15.0          # k_F in U = -eps k_F R_F^2 ln[1 - (r / R_F sigma)^2]
fene_r_max: 1.5       # R_F, maximum bond extension
mass: 1.0             # monomer mass
