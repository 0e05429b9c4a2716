"""Fig. 5: hysteresis analysis of the last complete cycle.

Per run (one row each, e.g. M0, K30, P30): dP(rho) = P_dec - P_comp, distributions of
the monomer pressure difference dP_m at the frame densities, and D2min maps forward
(rho_t - drho -> rho_t) and reverse (rho_t -> rho_t - drho).

    python analysis/fig5.py RUN_M0 RUN_K30 RUN_P30 --delta-rho 1.3e-3 --out figs/
"""

import sys

from openmm_rings.results.scripts import figure_script

if __name__ == "__main__":
    sys.exit(figure_script("fig5", __doc__))
