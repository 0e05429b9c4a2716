"""Turn a run directory into its tables and figures (``openmm-rings analyze``).

:class:`RunAnalysis` computes each table on first use and keeps notes of what it
had to skip; :func:`analyze` writes every table and figure the run allows into
``RUN_DIR/analysis/`` (or another folder), plus ``notes.txt`` listing the skips (only
when there are any).

Files (each written only when the run allows it):

============================  ==========================================================
``branches.csv``              per leg: rho_J, Z_J, rho_unjam, rho_b, B_max and where, ...
``cycles.csv``                per complete cycle: loop area, dP minimum and where
``memory.csv``                pairs of legs of one direction: rms and max dP where both ran
``limit_cycle.csv``           P at probe densities per leg, change since the last cycle
``stroboscopic.csv``          consecutive visits of each turning density compared
``defects.csv``               N_def and fraction of z != 6 at each frame density
``frame_series.csv``          every frame: N_def, f_b and non-affine <dr^2> since the last
``hysteresis.csv``            dP(rho) of the last complete cycle
``monomer_stress.csv/.npz``   dP_m between the branches at shared frame densities
``d2min.csv``                 D2min per ring, forward and reverse, last cycle
``fig1_compression.png``      P(rho) of the first compression, P(Z), B, <a>, chi_a
``fig2_cycles.png``           cycles, P at probes, defect maps, N_def, rods, <cos dtheta>
``fig3_stroboscopic.png``     configuration at rho_t, rods, f_b, <dr^2>/<R_g^2>, dL^2
``fig4_memory.png``           P(rho) of the protocol, f_b per frame, stroboscopic <dr^2>
``fig5_hysteresis.png``       dP(rho), distributions of dP_m, D2min maps
============================  ==========================================================
"""

import math
from functools import cached_property
from pathlib import Path

import numpy as np

from openmm_rings.analysis import JAMMING_PRESSURE
from openmm_rings.errors import ParameterError

from . import structure
from .options import MAX_SERIES_FRAMES, check_densities, check_grid
from .rundir import RunDirectory
from .tables import TABLES, limit_cycle, write_table

ANALYSIS_DIR = "analysis"
NOTES_FILE = "notes.txt"


class RunAnalysis:
    """Tables of one run, computed on first use.

    Parameters
    ----------
    run : RunDirectory or path
    densities : sequence of float, optional
        Densities to analyse (probes, defect maps, monomer stress, D2min) instead of
        the protocol's ``output.densities``.
    grid : int, optional
        G of the grid Voronoi (default :func:`.structure.default_grid`).
    p_j : float
        Jamming threshold on P.
    label : str, optional
        Name of the run in legends and titles (default: the protocol name).
    max_frames : int
        Largest number of frames the frame-by-frame series analyses (each needs a
        Voronoi tessellation, about 1 s at 1e5 monomers); 0 for no limit.
    """

    def __init__(
        self,
        run,
        densities=None,
        grid=None,
        p_j=JAMMING_PRESSURE,
        label=None,
        max_frames=MAX_SERIES_FRAMES,
    ):
        self.run = run if isinstance(run, RunDirectory) else RunDirectory(run)
        self._label = label
        if int(max_frames) != max_frames or max_frames < 0:
            raise ParameterError("--max-frames", f"must be an integer >= 0, got {max_frames!r}")
        self.max_frames = int(max_frames)
        self.densities = check_densities(densities)
        self.grid = check_grid(grid)
        self.p_j = p_j
        self.notes = []
        self._tables = {}

    @property
    def label(self):
        """The run's name, for legends and titles."""
        return self._label if self._label is not None else self.run.name

    @cached_property
    def structures(self):
        """The :class:`.structure.FrameStructures` cache of this run."""
        return structure.FrameStructures(self.run, self.grid)

    def table(self, name):
        """The :class:`~.tables.Table` of a registered table (:data:`.tables.TABLES`),
        computed on first use; its notes join :attr:`notes`."""
        if name not in self._tables:
            table = TABLES[name].compute(self)
            self.notes.extend(table.notes)
            self._tables[name] = table
        return self._tables[name]

    @property
    def branch_rows(self):
        """Rows of ``branches.csv`` (:func:`.tables.branches.branch_table`)."""
        return self.table("branches").rows

    @property
    def cycle_rows(self):
        """Rows of ``cycles.csv``: complete cycles (:func:`.tables.cycles.cycle_table`)."""
        return self.table("cycles").rows

    @property
    def memory_rows(self):
        """Rows of ``memory.csv`` (Fig. 4's return-point test)."""
        return self.table("memory").rows

    @cached_property
    def probes(self):
        """Probe densities of the limit-cycle table."""
        return limit_cycle.probe_densities(self.run, self.densities)

    @property
    def limit_cycle_rows(self):
        """Rows of ``limit_cycle.csv``: P at :attr:`probes` on every leg."""
        return self.table("limit_cycle").rows

    @property
    def jamming_rows(self):
        """Rows of ``jamming.csv``: the contact network at each rho_J."""
        return self.table("jamming").rows

    @property
    def hysteresis_rows(self):
        """Rows of ``hysteresis.csv``: dP(rho) of the last complete cycle."""
        return self.table("hysteresis").rows

    @cached_property
    def defect_densities(self):
        """Densities of the defect series: the requested ones, else the protocol's
        ``output.densities``, else the most visited compression turning density."""
        chosen = self.densities or self.run.frame_densities()
        return list(chosen) or self.run.turning_densities(1)[:1]

    def frames_needed(self, what):
        """Whether the run has frames; if not, a note that ``what`` needs them."""
        if self.run.n_frames:
            return True
        self.notes.append(f"{what}: the run has no trajectory frames")
        return False

    @property
    def strobe_rows(self):
        """Rows of ``stroboscopic.csv``."""
        return self.table("stroboscopic").rows

    @property
    def defect_rows(self):
        """Rows of ``defects.csv`` at :attr:`defect_densities`."""
        return self.table("defects").rows

    @property
    def frame_series_rows(self):
        """Rows of ``frame_series.csv`` (empty past ``max_frames`` frames)."""
        return self.table("frame_series").rows

    @cached_property
    def shared_densities(self):
        """Densities of the monomer stress and D2min: the requested ones, else the
        protocol's ``output.densities``, else None (chosen from the frames)."""
        return self.densities or self.run.frame_densities() or None

    @property
    def stress(self):
        """``(rows, samples)`` of ``monomer_stress.csv`` and ``.npz``."""
        table = self.table("monomer_stress")
        return table.rows, table.arrays

    @property
    def d2min_rows(self):
        """Rows of ``d2min.csv``."""
        return self.table("d2min").rows

    def strobe_group(self, direction=1, rho=None):
        """Stroboscopic rows of one turning density (default: the most visited one)."""
        if rho is None:
            densities = self.run.turning_densities(direction)
            if not densities:
                return []
            rho = densities[0]
        return [
            row
            for row in self.strobe_rows
            if row["direction"] == direction
            and abs(math.log(row["rho_turn"] / rho)) <= self.run.density_tolerance
        ]


def write_tables(analysis, out):
    """Write every non-empty table of :data:`.tables.TABLES` into ``out``.

    Returns
    -------
    list of Path
        The files written (a table's ``.npz`` of arrays right after its CSV).
    """
    out = Path(out)
    written = []
    for name, module in TABLES.items():
        table = analysis.table(name)
        if table.rows:
            write_table(out / module.FILE, table.rows, module.COLUMNS)
            written.append(out / module.FILE)
            if table.arrays:
                np.savez(out / module.FILE.replace(".csv", ".npz"), **table.arrays)
                written.append(out / module.FILE.replace(".csv", ".npz"))
    return written


def analyze(path, out=None, densities=None, grid=None, figures=True, max_frames=MAX_SERIES_FRAMES):
    """Write a run's tables and figures.

    Parameters
    ----------
    path : str or Path
        The run directory.
    out : str or Path, optional
        Where to write (default ``RUN_DIR/analysis``); created if needed.
    densities : sequence of float, optional
        See :class:`RunAnalysis`.
    grid : int, optional
        See :class:`RunAnalysis`.
    figures : bool
        Also draw the figures.
    max_frames : int
        See :class:`RunAnalysis`.

    Returns
    -------
    written : list of Path
        Files written, ``notes.txt`` last (only when there are notes: a run with
        none gets no ``notes.txt``, and an earlier one in ``out`` is removed).
    notes : list of str
        What was skipped and why.
    """
    analysis = RunAnalysis(path, densities=densities, grid=grid, max_frames=max_frames)
    out = Path(out) if out is not None else analysis.run.path / ANALYSIS_DIR
    out.mkdir(parents=True, exist_ok=True)
    written = write_tables(analysis, out)
    if figures:
        from . import figures as figure_module

        written += figure_module.write_run_figures(analysis, out)
    notes = list(dict.fromkeys(analysis.notes))
    notes_file = out / NOTES_FILE
    if notes:
        notes_file.write_text("".join(f"{note}\n" for note in notes))
        written.append(notes_file)
    else:
        notes_file.unlink(missing_ok=True)  # an earlier analysis's notes are not this one's
    return written, notes
