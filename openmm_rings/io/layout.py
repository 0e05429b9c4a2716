"""The file names of a run directory (and of a sweep directory), shared by the writers and
the readers."""

PROTOCOL_FILE = "protocol.yaml"
TOPOLOGY_FILE = "topology.psf"
TRAJECTORY_FILE = "trajectory.nc"
GSD_FILE = "trajectory.gsd"
OBSERVABLES_FILE = "observables.csv"
CHECKPOINT_FILE = "checkpoint.npz"
STATUS_FILE = "status.json"
EQUILIBRATION_FILE = "equilibration.json"
"""How the initial state was prepared: Langevin time, ring-centre travel, platform."""
EQUILIBRATION_CHECKPOINT_FILE = "equilibration_checkpoint.npz"
"""The Langevin state at the end of the last segment of an equilibration still going
(removed once the quenched state is checkpointed): a stopped run's ``--resume`` goes on
from it."""
FORK_FILE = "forked_from.json"
LOCK_FILE = ".lock"

SWEEP_FILE = "sweep.yaml"
"""A sweep directory's copy of its sweep file (beside one run directory per run)."""
SUMMARY_FILE = "summary.csv"
"""A sweep directory's table of runs (:func:`openmm_rings.sweep.summary.write_summary`)."""
