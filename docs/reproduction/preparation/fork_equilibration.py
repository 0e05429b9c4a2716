"""Fork a stopped or running equilibration at its stored segment, with a lower travel target.

Issue 18, item 1: the 100-ring M0 preparation to one ring diameter is hours on a CPU core.
This copies its last segment state (``equilibration_checkpoint.npz``) into a new run
directory whose protocol differs from the source's only in ``name`` and
``initial.center_travel``, stamped with that protocol, so that ``openmm-rings run NEW.yaml
--out DIR --resume`` goes on from it: one more interval of dynamics, the check (met if the
state has moved that far), the quench and the compression. The fork is the source's
trajectory up to the checkpoint, stopped at the first check after it; a run of the new
protocol from scratch would have stopped at the first check past its target instead.
``equilibration_fork.json`` records the source, the time and the travel at the fork::

    python docs/reproduction/preparation/fork_equilibration.py runs/equilibrated_M0 \\
        protocols/100rings/jamming_equilibrated_M0_travel09.yaml runs/equilibrated_M0_travel09
    openmm-rings run protocols/100rings/jamming_equilibrated_M0_travel09.yaml \\
        --out runs/equilibrated_M0_travel09 --resume
"""

import argparse
import json
import shutil
import sys
from pathlib import Path

from openmm_rings import io
from openmm_rings.dynamics import center_rms
from openmm_rings.io.layout import EQUILIBRATION_CHECKPOINT_FILE, PROTOCOL_FILE, TOPOLOGY_FILE
from openmm_rings.io.rundir import read_protocol
from openmm_rings.protocol.prepare import build_assembly, load_protocol, protocol_hash


def _without_travel(protocol):
    """The protocol less what a fork may change."""
    out = {k: v for k, v in protocol.items() if k != "name"}
    out["initial"] = {k: v for k, v in out["initial"].items() if k != "center_travel"}
    return out


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("source", type=Path, help="run directory holding an equilibration checkpoint")
    p.add_argument("protocol", type=Path, help="the new protocol (name, center_travel differ)")
    p.add_argument("out", type=Path, help="new run directory (must not exist)")
    args = p.parse_args(argv)
    old, new = read_protocol(args.source), load_protocol(args.protocol)
    if _without_travel(old) != _without_travel(new):
        sys.exit(f"refused: {args.protocol} differs from {args.source / PROTOCOL_FILE} in more "
                 "than name and initial.center_travel")
    if args.out.exists():
        sys.exit(f"refused: {args.out} exists")
    arrays, meta = io.load_checkpoint(args.source / EQUILIBRATION_CHECKPOINT_FILE)
    assembly = build_assembly(new)
    travel = center_rms(assembly, arrays["positions"] - arrays["origin"]) / meta["ring_diameter"]
    tmp = args.out.with_name(args.out.name + ".tmp")
    shutil.rmtree(tmp, ignore_errors=True)
    tmp.mkdir(parents=True)
    shutil.copy(args.source / TOPOLOGY_FILE, tmp / TOPOLOGY_FILE)
    shutil.copy(args.protocol, tmp / PROTOCOL_FILE)
    io.save_checkpoint(tmp / EQUILIBRATION_CHECKPOINT_FILE, arrays,
                       {**meta, "protocol_sha256": protocol_hash(new), "travel": travel})
    record = {"source": str(args.source), "source_protocol_sha256": meta["protocol_sha256"],
              "steps": meta["steps"], "tau": meta["steps"] * new["initial"]["timestep"],
              "travel": travel, "center_travel": new["initial"]["center_travel"]}
    (tmp / "equilibration_fork.json").write_text(json.dumps(record, indent=1) + "\n")
    tmp.rename(args.out)
    print(json.dumps(record))


if __name__ == "__main__":
    main()
