"""Fig. 3: cyclic compression of polydisperse assemblies.

Per run (one row each, e.g. K30 then P30): P(rho) of every cycle, P at the probes
against cycle, the configuration at rho_t coloured by coordination, rods over the last
``--last`` visits of rho_t coloured by cos dtheta and scaled by |da|; then f_b,
<dr^2>/<R_g^2> and dL^2 against cycle for all runs.

    python analysis/fig3.py RUN_K30 RUN_P30 --out figs/
"""

import sys

from openmm_rings.results.scripts import figure_script

if __name__ == "__main__":
    sys.exit(figure_script("fig3", __doc__))
