"""Read-only access to a run directory written by :mod:`openmm_rings.protocol.runner`.

:class:`RunDirectory` joins the three records of a run: the per-step table
(``observables.csv``, one row per quasistatic step), the frames (``trajectory.nc``,
a subset of the steps, each carrying its ``step``) and the rings (``checkpoint.npz``).
A frame is joined to its observables row by its step, which gives it a leg, a
direction and a cycle.

Legs are the schedule's legs as :func:`openmm_rings.results.legs.branches` cuts
them: the rows of one leg, with the state the leg starts from prepended, so that a
turning point (the last row of a leg) is also the first sample of the next leg. A
frame belongs to the leg of its own row only, so every frame is in exactly one leg.

A run is read as of its last checkpoint (through :class:`openmm_rings.io.rundir.RunRecord`,
the one reader of run directories): rows and frames written after it (by a run that
is still going, or was killed) are left out, as a resume would cut them, so a running run
can be analysed while it runs.

Densities are matched to within half a grid step: interior steps lie on the grid
L_j = L_0 alpha^j, so |ln(rho / rho_target)| <= |ln alpha| picks at most one step
of a leg (rho ~ L^-2 moves by 2 |ln alpha| per step in log scale).
"""

from dataclasses import replace
from functools import cached_property

import numpy as np

from openmm_rings.errors import ParameterError
from openmm_rings.io.layout import CHECKPOINT_FILE, OBSERVABLES_FILE
from openmm_rings.io.rundir import RunRecord
from openmm_rings.protocol.schema import default

from .legs import Leg, branches, cluster_densities

_CACHED_FRAMES = 8


class RunDirectory(RunRecord):
    """A run directory, read lazily through :class:`openmm_rings.io.rundir.RunRecord`.

    Parameters
    ----------
    path : str or Path
        The run directory. It must hold ``observables.csv`` with at least one row;
        the other files are optional and the analyses that need them say so.

    Raises
    ------
    ParameterError
        Field ``RUN_DIR``, when the path is not a run directory.
    """

    def __init__(self, path):
        super().__init__(path)
        if not self.path.is_dir():
            raise ParameterError("RUN_DIR", f"{self.path} is not a directory")
        if not (self.path / OBSERVABLES_FILE).is_file():
            raise ParameterError(
                "RUN_DIR", f"{self.path} holds no {OBSERVABLES_FILE}: not a run directory"
            )
        if len(self.observables["step"]) == 0:
            raise ParameterError("RUN_DIR", f"{self.path / OBSERVABLES_FILE} has no rows yet")
        self._positions = {}

    def __repr__(self):
        return f"RunDirectory({str(self.path)!r})"

    @property
    def name(self):
        """A label for the run: the protocol name, else the directory name."""
        return self.protocol.get("name") or self.path.name

    @property
    def n_rows(self):
        """Rows of the observables table (the initial state and every step)."""
        return len(self.observables["step"])

    @property
    def ring_K(self):
        """(n_rings,) bending stiffness per ring, or None without a checkpoint."""
        if self.checkpoint is None:
            return None
        return np.asarray(self.checkpoint["ring_K"], dtype=np.float64)

    @cached_property
    def ring_index(self):
        """(N,) ring of each monomer: ``repeat(arange(n_rings), ring_sizes)``."""
        return np.repeat(np.arange(self.ring_sizes.size), self.ring_sizes)

    @property
    def n_rings(self):
        """Number of rings."""
        return int(self.ring_sizes.size)

    # --- legs and cycles -----------------------------------------------------------

    @cached_property
    def legs(self):
        """Every leg in run order (list of :class:`Leg`)."""
        leg_column = self.observables["leg"]
        cut = branches(self.observables)
        legs = [
            Leg(int(leg_column[rows[-1]]), cycle, direction, np.asarray(rows))
            for rows, direction, cycle in cut
        ]
        if legs and not self._last_leg_ended(legs[-1]):
            legs[-1] = replace(legs[-1], complete=False)
        return legs

    def _last_leg_ended(self, leg):
        """A run's last leg has ended when the run is done or it sits on a leg target.

        Interior steps lie on the density grid and a leg's last step lands exactly on
        its target, so a last density equal (to 1e-9) to one of the protocol's targets
        means the leg is over even while the run is still going.
        """
        if self.status.get("status") == "done":
            return True
        rho = float(self.observables["rho"][leg.turning_row])
        return any(abs(rho / target - 1.0) <= 1e-9 for target in self.leg_targets)

    @cached_property
    def leg_targets(self):
        """Target densities of the protocol's legs, in schedule order (each once, not
        per repeat), ``[rho, ...]``."""
        targets = []
        for item in self.protocol.get("schedule", []):
            for leg in item.get("legs", [item]) if isinstance(item, dict) else []:
                if isinstance(leg, dict) and "to" in leg:
                    targets.append(float(leg["to"]))
        return targets

    @cached_property
    def complete_cycles(self):
        """``(cycle, compression leg, decompression leg)`` for each complete cycle.

        A complete cycle is a compression leg followed directly by a decompression
        that has ended.
        """
        return [
            (up.cycle, up, down)
            for up, down in zip(self.legs[:-1], self.legs[1:], strict=True)
            if up.direction == 1 and down.direction == -1 and down.complete
        ]

    @property
    def first_compression(self):
        """The first compression :class:`Leg`, or None."""
        return next((leg for leg in self.legs if leg.direction == 1), None)

    @cached_property
    def alpha(self):
        """Compression factor per step: the protocol's ``step.alpha``, else estimated from
        the rows, else the schema's default."""
        alpha = self.protocol.get("step", {}).get("alpha")
        if alpha is not None:
            return float(alpha)
        steps = np.abs(np.diff(np.log(self.observables["L"])))
        steps = steps[steps > 0]
        return float(np.exp(-np.median(steps))) if steps.size else default("step.alpha")

    @property
    def density_tolerance(self):
        """Half a grid step in ln(rho): |ln alpha|."""
        return abs(np.log(self.alpha))

    def row_at_density(self, leg, rho):
        """The row of a leg (own rows) nearest ``rho`` within half a grid step, or None."""
        rows = leg.own_rows
        if rows.size == 0:
            return None
        distance = np.abs(np.log(self.observables["rho"][rows] / rho))
        best = int(np.argmin(distance))
        return int(rows[best]) if distance[best] <= self.density_tolerance else None

    def turning_densities(self, direction=1):
        """Distinct densities that legs of ``direction`` end on, most visited first.

        Returns
        -------
        list of float
            Ties in the number of visits are ordered by density, highest first for
            compression and lowest first for decompression.
        """
        ends = [
            float(self.observables["rho"][leg.turning_row])
            for leg in self.legs
            if leg.direction == direction and leg.complete
        ]
        groups = cluster_densities(ends, self.density_tolerance)
        groups.sort(key=lambda g: (-len(g), -direction * g[0]))
        return [g[0] for g in groups]

    # --- frames ------------------------------------------------------------------

    @cached_property
    def frames(self):
        """Per-frame index joined to the observables, dict of (n_frames,) arrays.

        Keys: ``frame``, ``step``, ``row`` (observables row, -1 if the table has no row
        for that step yet), ``rho``, ``box_length``, ``P``, ``cycle``, ``leg``,
        ``direction`` (0 for the initial state), ``turning`` (the frame is the last
        step of its leg). Frames without a row are dropped. Empty without a
        trajectory.
        """
        keys = ("frame", "step", "row", "rho", "box_length", "P", "cycle", "leg", "direction")
        if not self.has_trajectory:
            empty = {key: np.zeros(0, dtype=np.int64) for key in keys}
            empty["turning"] = np.zeros(0, dtype=bool)
            return empty
        steps, box, _ = self.frame_index
        table_steps = self.observables["step"]
        where = np.clip(np.searchsorted(table_steps, steps), 0, len(table_steps) - 1)
        rows = np.where(table_steps[where] == steps, where, -1)
        keep = rows >= 0
        rows = rows[keep]
        turning = np.zeros(self.n_rows, dtype=bool)
        turning[[leg.turning_row for leg in self.legs if leg.complete]] = True
        obs = self.observables
        return {
            "frame": np.flatnonzero(keep),
            "step": steps[keep],
            "row": rows,
            "rho": obs["rho"][rows],
            "box_length": box[keep],
            "P": obs["P"][rows],
            "cycle": obs["cycle"][rows],
            "leg": obs["leg"][rows],
            "direction": obs["direction"][rows],
            "turning": turning[rows],
        }

    @property
    def n_frames(self):
        """Frames joined to an observables row."""
        return int(self.frames["frame"].size)

    def frame_info(self, frame):
        """The joined index entry of one frame (dict of scalars)."""
        position = self._frame_position(frame)
        return {key: values[position].item() for key, values in self.frames.items()}

    def _frame_position(self, frame):
        position = np.searchsorted(self.frames["frame"], frame)
        if position >= self.n_frames or self.frames["frame"][position] != frame:
            raise IndexError(f"{self.path}: no frame {frame} joined to the observables")
        return int(position)

    @property
    def has_precise_positions(self):
        """Whether the trajectory stores exact float64 ``positions``."""
        return self.frame_index[2]

    def positions(self, frame):
        """(N, 3) float64 monomer positions of a frame (reduced units).

        The exact ``positions`` when the trajectory stores them, else the float32
        ``coordinates`` converted to float64.
        """
        if frame not in self._positions:
            data = self.read_frames(slice(frame, frame + 1))
            key = "positions" if "positions" in data else "coordinates"
            if len(self._positions) >= _CACHED_FRAMES:
                self._positions.pop(next(iter(self._positions)))
            self._positions[frame] = np.asarray(data[key][0], dtype=np.float64)
        return self._positions[frame]

    def box_length(self, frame):
        """Box side L of a frame (reduced units)."""
        return float(self.frames["box_length"][self._frame_position(frame)])

    def frames_of_leg(self, leg):
        """Frames whose rows are a leg's own rows, in order (ndarray of int)."""
        return self.frames["frame"][self._in_leg(leg)]

    def _in_leg(self, leg):
        return (self.frames["leg"] == leg.number) & (self.frames["direction"] != 0)

    def turning_frame(self, leg):
        """The frame at the leg's last step, or None if none was written (or the leg
        has not ended)."""
        if not leg.complete:
            return None
        hits = self.frames["frame"][self.frames["row"] == leg.turning_row]
        return int(hits[0]) if hits.size else None

    def turning_frames(self, direction=None):
        """Frames at the end of a leg (of one direction, if given), in run order."""
        mask = self.frames["turning"]
        if direction is not None:
            mask = mask & (self.frames["direction"] == direction)
        return self.frames["frame"][mask]

    def turning_points(self, direction=None, rho=None):
        """Turning frames with their legs, optionally of one direction and density.

        Parameters
        ----------
        direction : int, optional
            +1: ends of compression legs (maxima), -1: ends of decompressions (minima).
        rho : float, optional
            Keep the turning points within half a grid step of this density.

        Returns
        -------
        list of (int, Leg)
            ``(frame, leg)`` in run order; ``leg.cycle`` is the cycle of the visit.
        """
        out = []
        for leg in self.legs:
            if direction is not None and leg.direction != direction:
                continue
            frame = self.turning_frame(leg)
            if frame is None:
                continue
            if rho is not None:
                here = self.observables["rho"][leg.turning_row]
                if abs(np.log(here / rho)) > self.density_tolerance:
                    continue
            out.append((frame, leg))
        return out

    def frames_at_density(self, rho, direction=None):
        """For each leg (of ``direction``, if given), its frame nearest ``rho``.

        Only frames within half a grid step of ``rho`` count.

        Returns
        -------
        list of (int, Leg)
            ``(frame, leg)`` in run order.
        """
        out = []
        for leg in self.legs:
            if direction is not None and leg.direction != direction:
                continue
            mine = self._in_leg(leg)
            if not np.any(mine):
                continue
            distance = np.abs(np.log(self.frames["rho"][mine] / rho))
            best = int(np.argmin(distance))
            if distance[best] <= self.density_tolerance:
                out.append((int(self.frames["frame"][mine][best]), leg))
        return out

    def frame_densities(self):
        """Densities that the protocol asked frames at (``output.densities``)."""
        return [float(rho) for rho in self.protocol.get("output", {}).get("densities", [])]

    def probe_densities(self):
        """Limit-cycle probe densities of the protocol's ``until`` blocks."""
        probes = []
        for item in self.protocol.get("schedule", []):
            if isinstance(item, dict) and "until" in item:
                probes.extend(float(p) for p in item["until"].get("probes", []))
        return sorted(set(probes))

    def assembly(self):
        """An :class:`openmm_rings.Assembly` of the run's rings, for force evaluation.

        Raises
        ------
        FileNotFoundError
            Without ``checkpoint.npz`` (ring stiffnesses are stored only there).
        """
        from openmm_rings import Assembly

        if self.checkpoint is None:
            raise FileNotFoundError(f"{self.path} holds no {CHECKPOINT_FILE}")
        checkpoint = self.checkpoint
        return Assembly.from_arrays(
            checkpoint["ring_sizes"],
            checkpoint["ring_K"],
            float(self.observables["L"][-1]),
            positions=checkpoint["positions"],
        )
