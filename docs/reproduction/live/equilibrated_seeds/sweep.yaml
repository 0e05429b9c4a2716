name: jamming_equilibrated_seeds_100rings
axes:
- seed
runs:
- name: seed-2
  parameters:
    seed: 2
- name: seed-3
  parameters:
    seed: 3
- name: seed-4
  parameters:
    seed: 4
- name: seed-5
  parameters:
    seed: 5
