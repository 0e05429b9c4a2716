"""Fig. 2: monodisperse rings under cyclic compression.

P(rho) of every cycle coloured by cycle number, P at the probe densities against
cycle, defect maps of the first and last cycle, N_def against cycle (``--compare``:
more runs, e.g. one cycling above rho_J), the configuration at rho_t, rods over the
last visits of rho_t and <cos dtheta> against cycle.

    python analysis/fig2.py RUN_M0 --compare RUN_M0_ABOVE_JAMMING --out figs/
"""

import sys

from openmm_rings.results.scripts import figure_script

if __name__ == "__main__":
    sys.exit(figure_script("fig2", __doc__))
