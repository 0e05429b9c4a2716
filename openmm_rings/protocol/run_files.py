"""The files of a run directory as a run writes them: description, tables, checkpoint, status.

:class:`RunFiles` is the writing half of :class:`openmm_rings.protocol.runner.Run` (which
inherits it): the resolved protocol and topology, the observables table and the two
trajectory files (fed the same frames), the atomic checkpoints (of the equilibration while
it runs, then of the steps) and ``status.json``. The
reading half of a run directory is :mod:`openmm_rings.io.rundir`.
"""

import json
import sys
import threading
import time

import yaml

from openmm_rings import io
from openmm_rings.dynamics import DynamicsCheckpoint, ring_diameter, segment_steps
from openmm_rings.errors import ParameterError
from openmm_rings.io.layout import (
    CHECKPOINT_FILE,
    EQUILIBRATION_CHECKPOINT_FILE,
    EQUILIBRATION_FILE,
    GSD_FILE,
    OBSERVABLES_FILE,
    PROTOCOL_FILE,
    STATUS_FILE,
    TOPOLOGY_FILE,
    TRAJECTORY_FILE,
)
from openmm_rings.protocol.observe import COLUMNS
from openmm_rings.protocol.prepare import protocol_hash

FRAME_VARIABLES = ("density", "step", "cycle", "pressure")

STATUS_LOCK = threading.RLock()
"""Held while status.json is written (by the run, or by ``Run.record_stop``)."""


class RunFiles:
    """Writers of a run directory's files; needs ``directory``, ``protocol``, ``assembly``,
    ``platform``, ``total_steps`` and ``upgraded_from`` on the instance."""

    def create(self):
        """Start the run directory: the resolved protocol, the topology and empty tables.

        Returns
        -------
        observables : openmm_rings.io.ObservablesWriter
        trajectory : openmm_rings.io.FrameWriters
            trajectory.nc and trajectory.gsd, fed the same frames.
        """
        self._write_description()
        return self._open_tables()

    def _write_description(self):
        self.directory.mkdir(parents=True, exist_ok=True)
        io.atomic_write_text(
            self.directory / PROTOCOL_FILE, yaml.safe_dump(self.protocol, sort_keys=False)
        )
        io.write_topology(self.directory / TOPOLOGY_FILE, self.assembly.ring_sizes)

    def _write_equilibration(self, prepared):
        """equilibration.json: how the initial state was prepared
        (:class:`openmm_rings.dynamics.Equilibration`)."""
        record = prepared.record()
        if prepared.center_travel > 0:
            print(file=sys.stderr)  # ends the equilibration progress line
        io.atomic_write_text(self.directory / EQUILIBRATION_FILE, json.dumps(record, indent=1))
        if not prepared.reached:
            print(f"warning: the ring centres moved {record['center_rms']:.3g} (rms) in "
                  f"{record['duration']:g} tau, short of initial.center_travel = "
                  f"{record['center_travel']:g} ring diameters ({record['ring_diameter']:.3g});"
                  " the run goes on from this state", file=sys.stderr)

    def _save_equilibration_state(self, state):
        """equilibration_checkpoint.npz: where a stopped equilibration resumes
        (a :class:`openmm_rings.dynamics.DynamicsCheckpoint`)."""
        io.save_checkpoint(
            self.directory / EQUILIBRATION_CHECKPOINT_FILE,
            state.arrays(),
            {"protocol_sha256": self.protocol_hash(), "steps": state.steps,
             "segment_steps": state.segment_steps, "ring_diameter": state.ring_diameter,
             "wall_s": state.wall_s, "dynamics_platform": state.platform,
             "travel": state.travel, "platform_steps": state.history()},
        )

    def _equilibration_state(self):
        """The stored :class:`~openmm_rings.dynamics.DynamicsCheckpoint`, or None."""
        path = self.directory / EQUILIBRATION_CHECKPOINT_FILE
        if not path.exists():
            return None
        arrays, meta = io.load_checkpoint(path)
        if meta["protocol_sha256"] not in self.protocol_hashes():
            raise ParameterError("--resume", (
                f"{path} belongs to another protocol; remove it to prepare the run's "
                "initial state afresh"))
        if "segment_steps" not in meta:  # stored by the first version of 2026-12-18 (on CPU)
            initial = self.protocol["initial"]
            meta["segment_steps"] = segment_steps(
                initial["equilibration_time"], initial["timestep"], initial["center_travel"])
            meta["ring_diameter"] = ring_diameter(self.assembly, self.assembly.positions,
                                                  self.assembly.box_length)
        return DynamicsCheckpoint(arrays["positions"], arrays["velocities"], arrays["origin"],
                                  int(meta["steps"]), int(meta["segment_steps"]),
                                  float(meta["ring_diameter"]), float(meta["wall_s"]),
                                  meta.get("dynamics_platform", "CPU"),
                                  float(meta.get("travel", "nan")),
                                  dict(meta.get("platform_steps", {})))

    @staticmethod
    def _equilibration_progress(duration, travel):
        print(f"\requilibration: {duration:g} tau, ring centres moved {travel:.2f} diameters "
              "(rms)", end="", file=sys.stderr, flush=True)

    def _open_tables(self):
        observables = io.ObservablesWriter(self.directory / OBSERVABLES_FILE, COLUMNS)
        trajectory = io.TrajectoryWriter(
            self.directory / TRAJECTORY_FILE,
            self.assembly.n_monomers,
            extra=FRAME_VARIABLES,
            title=self.protocol["name"],
            precise=self.protocol["output"]["precise_frames"],
        )
        viewer = io.GsdWriter(self.directory / GSD_FILE, self.assembly.ring_sizes)
        return observables, io.FrameWriters(trajectory, viewer)

    def _resume_frames(self, n_frames):
        writers = [io.TrajectoryWriter.resume(self.directory / TRAJECTORY_FILE, n_frames)]
        # A run begun before trajectory.gsd existed goes on without one.
        if (self.directory / GSD_FILE).exists():
            writers.append(
                io.GsdWriter.resume(self.directory / GSD_FILE, n_frames, self.assembly.ring_sizes)
            )
        return io.FrameWriters(*writers)

    @staticmethod
    def write_frame(trajectory, positions, row):
        """Append the frame of one observables row (its L, step, cycle, rho and P)."""
        trajectory.write(
            positions,
            row["L"],
            time=row["step"],
            density=row["rho"],
            step=row["step"],
            cycle=row["cycle"],
            pressure=row["P"],
        )

    def save_checkpoint(self, cursor, positions, rows, frames, unconverged):
        """Write ``checkpoint.npz`` and a ``running`` status; tables must be on disk first.

        Parameters
        ----------
        cursor : Cursor
            The schedule cursor after the last step taken.
        positions : ndarray, shape (N, 3)
            Minimized coordinates of that step, float64, reduced units.
        rows, frames : int
            Rows of ``observables.csv`` and frames of ``trajectory.nc`` a resume keeps.
        unconverged : int
            Steps so far that missed the force tolerance.
        """
        meta = {
            "cursor": cursor.as_dict(),
            "rows": rows,
            "frames": frames,
            "unconverged": unconverged,
            "protocol_sha256": self.protocol_hash(),
        }
        io.save_checkpoint(
            self.directory / CHECKPOINT_FILE,
            {
                "positions": positions,
                "ring_sizes": self.assembly.ring_sizes,
                "ring_K": self.assembly.ring_K,
            },
            meta,
        )
        if self.upgraded_from is not None:  # the checkpoint now carries the new hash
            io.atomic_write_text(
                self.directory / PROTOCOL_FILE, yaml.safe_dump(self.protocol, sort_keys=False)
            )
            self.upgraded_from = None
        self._write_status(cursor, unconverged, "running")

    def protocol_hash(self):
        """:func:`protocol_hash` of this run's protocol."""
        return protocol_hash(self.protocol)

    def protocol_hashes(self):
        """The protocol hashes a stored state of this run may carry: its protocol's, and
        on a ``--resume`` that added fields with their defaults, the stored protocol's."""
        known = {self.protocol_hash()}
        if self.upgraded_from is not None:
            known.add(protocol_hash(self.upgraded_from))
        return known

    def _write_status(self, cursor, unconverged, status, error=None):
        summary = {
            "status": status,
            "steps": cursor.step,
            "expected_steps": self.total_steps,
            "cycles": cursor.cycle,
            "unconverged_steps": unconverged,
            "limit_cycles": cursor.converged_cycles,
            "platform": self.platform,
            "updated": time.strftime("%Y-%m-%dT%H:%M:%S%z"),
        }
        if error:
            summary["error"] = error
        with STATUS_LOCK:
            io.atomic_write_text(self.directory / STATUS_FILE, json.dumps(summary, indent=2))
        return summary
