"""Fig. 1: response to compression.

P(rho) of the first compression of each run with snapshots and a P(Z) inset (Z_J and
rho_J marked), then B(rho), <a>(rho) and chi_a(rho) of all runs (rho_b dashed).

    python analysis/fig1.py RUN_M0 RUN_K30 RUN_P30 --out figs/
"""

import sys

from openmm_rings.results.scripts import figure_script

if __name__ == "__main__":
    sys.exit(figure_script("fig1", __doc__))
