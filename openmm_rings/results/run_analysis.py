"""Turn a run directory into its tables and figures (``openmm-rings analyze``).

:class:`RunAnalysis` computes each table on first use and keeps notes of what it
had to skip; :func:`analyze` writes every table and figure the run allows into
``RUN_DIR/analysis/`` (or another folder), plus ``notes.txt`` listing the skips.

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

from . import jamming, structure, tables
from .branches import (
    BRANCH_COLUMNS,
    CYCLE_COLUMNS,
    MEMORY_COLUMNS,
    branch_table,
    cycle_table,
    memory_table,
)
from .options import MAX_SERIES_FRAMES, check_densities, check_grid
from .rundir import RunDirectory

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

    @property
    def label(self):
        """The run's name, for legends and titles."""
        return self._label if self._label is not None else self.run.name

    @cached_property
    def structures(self):
        """The :class:`.structure.FrameStructures` cache of this run."""
        return structure.FrameStructures(self.run, self.grid)

    def _keep(self, result):
        *values, notes = result
        self.notes.extend(notes)
        return values[0] if len(values) == 1 else tuple(values)

    @cached_property
    def branch_rows(self):
        """:func:`.branches.branch_table` of the run."""
        rows = branch_table(self.run.observables, self.p_j)
        if not rows:
            self.notes.append("branches: the run has not taken a step yet")
        return rows

    @cached_property
    def cycle_rows(self):
        """:func:`.branches.cycle_table` of the run."""
        rows = cycle_table(self.run.observables, self.p_j)
        ended = {entry[0] for entry in self.run.complete_cycles}
        if any(row["cycle"] not in ended for row in rows):
            self.notes.append("cycles: the last cycle has not ended yet and is left out")
            rows = [row for row in rows if row["cycle"] in ended]
        if not rows:
            self.notes.append(
                "cycles: no complete cycle (a compression followed by a decompression)"
            )
        return rows

    @cached_property
    def memory_rows(self):
        """:func:`.branches.memory_table` of the run (Fig. 4's return-point test)."""
        rows = memory_table(self.run.observables)
        if not rows:
            self.notes.append("memory: no two legs of one direction share 3 densities")
        return rows

    @cached_property
    def probes(self):
        """Probe densities of the limit-cycle table."""
        return tables.probe_densities(self.run, self.densities)

    @cached_property
    def limit_cycle_rows(self):
        """:func:`.tables.limit_cycle_table` at :attr:`probes`."""
        return self._keep(tables.limit_cycle_table(self.run, self.probes))

    @cached_property
    def jamming_rows(self):
        """:func:`.jamming.jamming_contact_table`: the contact network at each rho_J."""
        return self._keep(jamming.jamming_contact_table(self.run, self.p_j))

    @cached_property
    def hysteresis_rows(self):
        """:func:`.tables.hysteresis_table` of the last complete cycle."""
        return self._keep(tables.hysteresis_table(self.run))

    @cached_property
    def defect_densities(self):
        """Densities of the defect series: the requested ones, else the protocol's
        ``output.densities``, else the most visited compression turning density."""
        chosen = self.densities or self.run.frame_densities()
        return list(chosen) or self.run.turning_densities(1)[:1]

    def _frames_needed(self, what):
        if self.run.n_frames:
            return True
        self.notes.append(f"{what}: the run has no trajectory frames")
        return False

    @cached_property
    def strobe_rows(self):
        """:func:`.structure.stroboscopic_table`."""
        if not self._frames_needed("stroboscopic series"):
            return []
        return self._keep(structure.stroboscopic_table(self.run, self.structures))

    @cached_property
    def defect_rows(self):
        """:func:`.structure.defect_table` at :attr:`defect_densities`."""
        if not self._frames_needed("defects"):
            return []
        return self._keep(structure.defect_table(self.run, self.structures, self.defect_densities))

    @cached_property
    def frame_series_rows(self):
        """:func:`.structure.frame_series_table`."""
        if not self._frames_needed("frame series"):
            return []
        if self.max_frames and self.run.n_frames > self.max_frames:
            self.notes.append(
                f"frame series: skipped, {self.run.n_frames} frames is more than "
                f"--max-frames {self.max_frames}"
            )
            return []
        return self._keep(structure.frame_series_table(self.run, self.structures))

    @cached_property
    def _shared_densities(self):
        return self.densities or self.run.frame_densities() or None

    @cached_property
    def stress(self):
        """``(rows, samples)`` of :func:`.structure.monomer_stress_table`."""
        if not self._frames_needed("monomer stress"):
            return [], {}
        return self._keep(structure.monomer_stress_table(self.run, self._shared_densities))

    @cached_property
    def d2min_rows(self):
        """:func:`.structure.d2min_table`."""
        if not self._frames_needed("D2min"):
            return []
        return self._keep(structure.d2min_table(self.run, self.structures, self._shared_densities))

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


TABLES = (
    ("branches.csv", "branch_rows", BRANCH_COLUMNS),
    ("cycles.csv", "cycle_rows", CYCLE_COLUMNS),
    ("memory.csv", "memory_rows", MEMORY_COLUMNS),
    ("limit_cycle.csv", "limit_cycle_rows", tables.LIMIT_CYCLE_COLUMNS),
    ("hysteresis.csv", "hysteresis_rows", tables.HYSTERESIS_COLUMNS),
    ("jamming.csv", "jamming_rows", jamming.JAMMING_COLUMNS),
    ("stroboscopic.csv", "strobe_rows", structure.STROBE_COLUMNS),
    ("defects.csv", "defect_rows", structure.DEFECT_COLUMNS),
    ("frame_series.csv", "frame_series_rows", structure.FRAME_SERIES_COLUMNS),
    ("d2min.csv", "d2min_rows", structure.D2MIN_COLUMNS),
)


def write_tables(analysis, out):
    """Write every non-empty table of a :class:`RunAnalysis` into ``out``.

    Returns
    -------
    list of Path
        The files written.
    """
    out = Path(out)
    written = []
    for name, attribute, columns in TABLES:
        rows = getattr(analysis, attribute)
        if rows:
            tables.write_table(out / name, rows, columns)
            written.append(out / name)
    rows, samples = analysis.stress
    if rows:
        tables.write_table(out / "monomer_stress.csv", rows, structure.STRESS_COLUMNS)
        np.savez(out / "monomer_stress.npz", **samples)
        written += [out / "monomer_stress.csv", out / "monomer_stress.npz"]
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
        Files written, ``notes.txt`` last.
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
    (out / NOTES_FILE).write_text("".join(f"{note}\n" for note in notes))
    written.append(out / NOTES_FILE)
    return written, notes
