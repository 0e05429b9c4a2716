"""Which rings are the rattlers at jamming: their sizes (or stiffness) against the others'.

At rho_J a fraction of the rings carries no load (fewer than two contacts among the
rings left, removed recursively: ``jamming.csv``'s ``rattlers_2``;
:func:`openmm_rings.analysis.load_bearing`). In a polydisperse system, are they the
small rings, which fit in the gaps the large ones leave? For each run (its directory
with the first jamming's frame in ``trajectory.nc``: ``output.jamming_frames``, and its
``openmm-rings analyze`` tables), this recomputes the 2-core at the frame
``jamming.csv`` names for the first leg and writes one row: the rattlers' ring sizes
(monomers; with ``--by K`` their bending stiffness, for K30), the median of the
rattlers, of the load-bearing rings and of all rings, the rattlers' mean rank among all
rings (0 smallest, 1 largest; 0.5 if the quantity does not matter) and the one-sided
Mann-Whitney p that rattlers are smaller.
``--groups`` pools runs (e.g. the seeds of one system) into a row of their own, whose
ranks are taken within each run and whose p tests the pooled rattler ranks against
the other rings' (rings of different runs are not compared)::

    L=docs/reproduction/live; A=docs/reproduction
    python analysis/rattler_sizes.py $L/seeds_100/seed-{1,2,3,4,5}_system-P30 \\
        --tables $A/seeds_100/seed-{1,2,3,4,5}_system-P30 --groups P30 P30 P30 P30 P30 \\
        --out $A/seeds_100/rattlers_P30_size.csv

An entry's tables are ``RUN/analysis`` unless ``--tables`` names one folder per run. A
run whose first jamming kept no frame is an error naming it.
"""

import argparse
import csv
from pathlib import Path

import numpy as np
from scipy.stats import mannwhitneyu, rankdata

from openmm_rings.analysis import load_bearing, ring_contacts
from openmm_rings.io import atomic_write_csv
from openmm_rings.results.rundir import RunDirectory


def rattler_ranks(pairs, values):
    """The 2-core rattlers of one contact network and every ring's rank in ``values``.

    Parameters
    ----------
    pairs : array_like of int, shape (M, 2)
        Contacting ring pairs.
    values : array_like, shape (n_rings,)
        A per-ring quantity: monomers, or bending stiffness K (energy).

    Returns
    -------
    rattler : ndarray of bool, shape (n_rings,)
        Rings outside the 2-core.
    rank : ndarray of float, shape (n_rings,)
        Rank in [0, 1] (ties share their mean rank; all 0.5 for equal values).
    """
    values = np.asarray(values)
    kept, _ = load_bearing(pairs, values.size, min_contacts=2)
    rank = (rankdata(values) - 1) / max(values.size - 1, 1)
    return ~kept, rank


def summary(label, by, values, rattler, rank):
    """One output row from ``values``, ``rattler`` and ``rank`` (as :func:`rattler_ranks`)."""
    inside, outside = rank[rattler], rank[~rattler]
    differ = inside.size and outside.size and np.ptp(rank) > 0
    return {
        "run": label, "by": by, "rings": values.size, "rattlers": int(rattler.sum()),
        "rattler_values": ";".join(f"{v:g}" for v in sorted(values[rattler])),
        "median_rattlers": float(np.median(values[rattler])) if inside.size else np.nan,
        "median_load_bearing": float(np.median(values[~rattler])),
        "median_all": float(np.median(values)),
        "rattler_mean_rank": float(inside.mean()) if inside.size else np.nan,
        "p_smaller": (float(mannwhitneyu(inside, outside, alternative="less").pvalue)
                      if differ else np.nan),
    }


def run_rattlers(path, tables, by="size"):
    """``(values, rattler, rank)`` at the first jamming of the run at ``path``: ring sizes
    (``by="size"``) or bending stiffness (``by="K"``)."""
    with open(tables / "jamming.csv") as handle:
        first = next((r for r in csv.DictReader(handle) if r["leg"] == "0"), None)
    if first is None or int(first["frame"]) < 0:
        raise SystemExit(f"{path}: its first jamming has no frame (output.jamming_frames)")
    run = RunDirectory(path)
    frame = int(first["frame"])
    pairs = ring_contacts(run.positions(frame), run.ring_index, run.box_length(frame))
    values = np.asarray(run.ring_sizes if by == "size" else run.ring_K)
    rattler, rank = rattler_ranks(pairs, values)
    if int(rattler.sum()) != int(first["rattlers_2"]):
        raise SystemExit(f"{path}: {int(rattler.sum())} rattlers at frame {frame}, but "
                         f"{tables / 'jamming.csv'} says {first['rattlers_2']}")
    return values, rattler, rank


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("runs", nargs="+", type=Path, help="run directories")
    p.add_argument("--tables", nargs="+", type=Path, help="their analysis tables, one per run")
    p.add_argument("--labels", nargs="+", help="row labels (default: the run folders' names)")
    p.add_argument("--groups", nargs="+", help="a group per run: each adds a pooled row")
    p.add_argument("--by", choices=("size", "K"), default="size",
                   help="rank rings by monomers (size) or bending stiffness (K)")
    p.add_argument("--out", type=Path, required=True, help="CSV to write")
    args = p.parse_args(argv)
    for name in ("tables", "labels", "groups"):
        given = getattr(args, name)
        if given is not None and len(given) != len(args.runs):
            p.error(f"--{name}: {len(given)} given for {len(args.runs)} runs")
    tables = args.tables or [run / "analysis" for run in args.runs]
    labels = args.labels or [run.name for run in args.runs]
    measured = [run_rattlers(run, table, args.by)
                for run, table in zip(args.runs, tables, strict=True)]
    rows = [summary(label, args.by, *one) for label, one in zip(labels, measured, strict=True)]
    for group in dict.fromkeys(args.groups or []):
        mine = [one for one, g in zip(measured, args.groups, strict=True) if g == group]
        rows.append(summary(f"{group} (pooled over {len(mine)} runs)", args.by,
                            *(np.concatenate(parts) for parts in zip(*mine, strict=True))))
    args.out.parent.mkdir(parents=True, exist_ok=True)
    atomic_write_csv(args.out, rows)
    for row in rows:
        print(f"{row['run']}: {row['rattlers']} of {row['rings']} rattlers, median {args.by} "
              f"{row['median_rattlers']:g} against {row['median_load_bearing']:g} "
              f"(all {row['median_all']:g}), mean rank {row['rattler_mean_rank']:.2f}, "
              f"p {row['p_smaller']:.2g}")


if __name__ == "__main__":
    main()
