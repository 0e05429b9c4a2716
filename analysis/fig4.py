"""Fig. 4: memory tests.

Per run (one column each, e.g. the K30 alternation and the P30 overdrive protocols):
P(rho) of the whole protocol coloured by cycle, f_b between consecutive frames with the
density on a twin axis, and the stroboscopic <dr^2> at every turning density.

    python analysis/fig4.py RUN_K30_MEMORY RUN_P30_MEMORY --out figs/

Every frame is analysed (one Voronoi tessellation each); --max-frames N skips runs
with more frames than N.
"""

import sys

from openmm_rings.results.scripts import figure_script

if __name__ == "__main__":
    sys.exit(figure_script("fig4", __doc__))
