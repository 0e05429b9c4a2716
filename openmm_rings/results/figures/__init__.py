"""The paper's figures (SPEC section 7): one module per figure, and their registry.

Every figure module has the same shape::

    NAME = "figN"                    # the script analysis/figN.py and the file stem
    FILE = "figN_what.png"           # the file ``analyze`` writes for one run
    def missing(analysis): ...       # why one run cannot have it, or None
    def draw(analyses, args=None): ...  # RunAnalysis list (+ script options) -> Figure

and optionally ``OPTIONS`` (extra ``add_argument`` calls of its script), ``AT_MOST``
(runs it takes) and ``MAX_FRAMES`` (the script's ``--max-frames`` default). A module
owns its figure's layout; the panels come from the shared drawing primitives in
:mod:`..panels`, :mod:`..maps` and :mod:`..plots`. Figures take
:class:`~openmm_rings.results.run_analysis.RunAnalysis` objects and return a
:class:`matplotlib.figure.Figure` (no pyplot state; saving to PNG uses the Agg canvas).

:data:`FIGURES` is the registry that :func:`write_run_figures` (``analyze``) and the
scripts (:func:`openmm_rings.results.scripts.figure_script`) iterate. Adding a figure is
one file here and one line in :data:`FIGURES` (plus, for a script, a three-line
``analysis/figN.py``).
"""

from pathlib import Path

from . import fig1_compression, fig2_cycles, fig3_stroboscopic, fig4_memory, fig5_hysteresis
from ._figure import DPI, save
from .fig1_compression import compression_snapshots, figure_compression
from .fig2_cycles import figure_cycles
from .fig3_stroboscopic import figure_stroboscopic
from .fig4_memory import figure_memory
from .fig5_hysteresis import figure_hysteresis

FIGURES = {
    "fig1": fig1_compression,
    "fig2": fig2_cycles,
    "fig3": fig3_stroboscopic,
    "fig4": fig4_memory,
    "fig5": fig5_hysteresis,
}
"""Figure name -> module, in the order ``analyze`` draws them."""

__all__ = [
    "DPI",
    "FIGURES",
    "compression_snapshots",
    "figure_compression",
    "figure_cycles",
    "figure_hysteresis",
    "figure_memory",
    "figure_stroboscopic",
    "save",
    "write_run_figures",
]


def write_run_figures(analysis, out):
    """Write every figure one run allows; the others are noted in ``analysis.notes``.

    Returns
    -------
    list of Path
    """
    out = Path(out)
    written = []
    for module in FIGURES.values():
        reason = module.missing(analysis)
        if reason is None:
            written.append(save(module.draw([analysis]), out / module.FILE))
        else:
            analysis.notes.append(f"{module.FILE}: skipped ({reason})")
    return written
