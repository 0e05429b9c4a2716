# Stiffness-polydisperse rings: K per ring, continuous uniform with standard
# deviation 30 % of the mean, i.e. on [K (1 - 0.3 sqrt3), K (1 + 0.3 sqrt3)].
# All angles of one ring share its K.
label: K30
n_rings: 1000
mean_monomers: 100
mean_stiffness: 100.0
size_polydispersity: 0.0
stiffness_polydispersity: 0.3
