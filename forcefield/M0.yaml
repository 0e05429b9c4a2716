# Monodisperse rings: every ring has n_m monomers and bending stiffness K.
label: M0
n_rings: 1000
mean_monomers: 100
mean_stiffness: 100.0
size_polydispersity: 0.0
stiffness_polydispersity: 0.0
