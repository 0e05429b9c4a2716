# Size-polydisperse rings: n_m per ring, uniform over the integers
# [n - h, n + h] with the smallest h whose standard deviation reaches 30 % of
# the mean (48..152 for n = 100, standard deviation 30.3).
label: P30
n_rings: 1000
mean_monomers: 100
mean_stiffness: 100.0
size_polydispersity: 0.3
stiffness_polydispersity: 0.0
