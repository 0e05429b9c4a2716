"""Replay the limit-cycle rule on a run's probe pressures for other tolerances.

The ``until`` rule (SPEC section 4, :class:`openmm_rings.protocol.schedule.Schedule`)
stops a block of cycles at the first cycle c for which P at every probe (both legs)
changed by less than the tolerance from cycle c - 1 to c, on ``consecutive`` cycles in a
row. This script reads a run's ``limit_cycle.csv`` (``openmm-rings analyze``: P at each
probe on every leg and its change since the previous cycle) and writes

- ``--changes``: per cycle, the largest change over the probes (what the rule compares);
- ``--out``: for each tolerance and each ``consecutive``, the cycle at which the rule
  would have stopped the run (empty where it would not have stopped within the cycles run).

So a tolerance can be chosen against the run's own transient and settled cycles.

    python analysis/limit_cycle_rule.py docs/reproduction/fig2_cycles_M0_100rings \\
        --tolerances 1e-4 1e-3 1.5e-3 2e-3 2.5e-3 3e-3 5e-3 --consecutive 1 2 3 4 5 \\
        --changes docs/reproduction/limit_cycle_rule/changes.csv \\
        --out docs/reproduction/limit_cycle_rule/replay.csv
"""

import argparse
import csv
import math
import sys
from pathlib import Path


def largest_changes(path):
    """Cycle -> largest |dP_previous| over the probes, for cycles with every probe compared.

    Parameters
    ----------
    path : Path
        A ``limit_cycle.csv``.

    Returns
    -------
    dict of int to float
        Only cycles whose every probe row has a change (the first cycle has none, and a
        cycle cut short by the end of the data lacks some probes).
    """
    rows = list(csv.DictReader(path.open()))
    probes = {(r["probe"], r["direction"]) for r in rows}
    by_cycle = {}
    for r in rows:
        by_cycle.setdefault(int(r["cycle"]), {})[(r["probe"], r["direction"])] = float(
            r["dP_previous"])
    return {c: max(abs(d) for d in seen.values()) for c, seen in sorted(by_cycle.items())
            if set(seen) == probes and not any(math.isnan(d) for d in seen.values())}


def stop_cycle(changes, tolerance, consecutive):
    """First cycle whose change and the ``consecutive - 1`` before it are below tolerance."""
    for cycle in sorted(changes):
        window = [changes.get(cycle - k, math.inf) for k in range(consecutive)]
        if all(change < tolerance for change in window):
            return cycle
    return None


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("run", type=Path, help="a run's analysis folder (or copy) with limit_cycle.csv")
    p.add_argument("--tolerances", nargs="+", type=float, required=True)
    p.add_argument("--consecutive", nargs="+", type=int, default=[1, 2, 3, 4, 5])
    p.add_argument("--changes", type=Path, help="CSV: cycle, largest change")
    p.add_argument("--out", type=Path, required=True, help="CSV: tolerance, consecutive, stop")
    args = p.parse_args(argv)
    table = args.run / "limit_cycle.csv"
    if not table.is_file():
        table = args.run / "analysis" / "limit_cycle.csv"
    if not table.is_file():
        p.error(f"{args.run}: no limit_cycle.csv (run `openmm-rings analyze` on it first)")
    changes = largest_changes(table)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    if args.changes:
        with args.changes.open("w", newline="") as handle:
            writer = csv.writer(handle)
            writer.writerow(["cycle", "largest_dP"])
            writer.writerows([c, f"{d:.6g}"] for c, d in changes.items())
    with args.out.open("w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(["tolerance", "consecutive", "stop_cycle"])
        for tolerance in args.tolerances:
            for consecutive in args.consecutive:
                stop = stop_cycle(changes, tolerance, consecutive)
                writer.writerow([tolerance, consecutive, "" if stop is None else stop])
                print(f"tolerance {tolerance:g}, {consecutive} consecutive: "
                      f"{'no stop' if stop is None else f'stops at cycle {stop}'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
