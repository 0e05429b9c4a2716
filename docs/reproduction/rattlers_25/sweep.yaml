name: rattlers_P30_reduced
axes:
- step.minimizer.polish
runs:
- name: step-minimizer-polish-auto
  parameters:
    step.minimizer.polish: auto
- name: step-minimizer-polish-none
  parameters:
    step.minimizer.polish: none
