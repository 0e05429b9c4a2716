"""Compare one leg of a run with one leg of another run (or of the same run).

The across-run memory test of Fig. 4: a run forked from another at the end of their
shared training (``openmm-rings run --from``) and then perturbed (an overdrive, a
sub-cycle) against the parent's leg at the same place of its schedule, unperturbed.
Legs are numbered as in each run's ``branches.csv`` (from 0, in run order). Prints the
``memory.csv`` columns for the pair: the shared densities, the rms and largest |dP| of
dP = P_b - P_a there, and the rms relative to the mean |P_a|.

    python analysis/compare_legs.py runs/fig4c_nested_P30 4 runs/fig4d_overdrive_subcycle_P30 8
"""

import argparse
import sys

from openmm_rings.errors import ParameterError
from openmm_rings.results import MEMORY_COLUMNS, RunDirectory, compare_branches


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("run_a", help="run directory of the earlier (reference) leg")
    p.add_argument("branch_a", type=int, help="its leg number (branch in branches.csv)")
    p.add_argument("run_b", help="run directory of the leg compared with it")
    p.add_argument("branch_b", type=int, help="its leg number")
    args = p.parse_args(argv)
    try:
        row = compare_branches(RunDirectory(args.run_a).observables, args.branch_a,
                               RunDirectory(args.run_b).observables, args.branch_b)
    except ParameterError as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    for name in MEMORY_COLUMNS:
        value = row[name]
        print(f"{name:13s} {value:.4g}" if isinstance(value, float) else f"{name:13s} {value}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
