"""Fig. 2: monodisperse rings under cyclic compression.

P(rho) of every cycle coloured by cycle number, P at the probe densities against
cycle, defect maps of the first and last cycle, N_def against cycle (``--compare``:
more runs, e.g. one cycling above rho_J), the configuration at rho_t, rods over the
last visits of rho_t and <cos dtheta> against cycle.

    python analysis/fig2.py RUN_M0 --compare RUN_M0_ABOVE_JAMMING --out figs/
"""

import sys

from openmm_rings.results.figures import figure_cycles
from openmm_rings.results.run_analysis import RunAnalysis
from openmm_rings.results.scripts import figure_main

OPTIONS = (
    (("--compare",), {"metavar": "RUN_DIR", "nargs": "+", "default": (),
                      "help": "runs whose N_def is drawn beside the main run's"}),
)  # fmt: skip


def draw(analyses, args):
    others = [RunAnalysis(run, densities=args.density, grid=args.grid) for run in args.compare]
    return figure_cycles(analyses[0], others=others)


if __name__ == "__main__":
    sys.exit(figure_main("fig2", draw, __doc__, options=OPTIONS, at_most=1))
