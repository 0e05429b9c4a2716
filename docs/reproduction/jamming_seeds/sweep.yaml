name: jamming_seeds_reduced
axes:
- system
- seed
runs:
- name: system-M0_seed-2
  parameters:
    system: M0
    seed: 2
- name: system-M0_seed-3
  parameters:
    system: M0
    seed: 3
- name: system-K30_seed-2
  parameters:
    system: K30
    seed: 2
- name: system-K30_seed-3
  parameters:
    system: K30
    seed: 3
- name: system-P30_seed-2
  parameters:
    system: P30
    seed: 2
- name: system-P30_seed-3
  parameters:
    system: P30
    seed: 3
