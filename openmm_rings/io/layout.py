"""The file names of a run directory, shared by the runner that writes it and the readers."""

PROTOCOL_FILE = "protocol.yaml"
TOPOLOGY_FILE = "topology.psf"
TRAJECTORY_FILE = "trajectory.nc"
OBSERVABLES_FILE = "observables.csv"
CHECKPOINT_FILE = "checkpoint.npz"
STATUS_FILE = "status.json"
FORK_FILE = "forked_from.json"
