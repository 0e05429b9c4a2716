"""Paired shifts of first-compression numbers between two preparations of the same seeds.

Reads a table of ``analysis/first_compressions.py`` (one row per run, its ``run`` column
the label) and pairs rows by label, ``BEFORE=AFTER`` (e.g. a seed's 20 tau start and the
same seed equilibrated to one ring diameter). For each column it writes the shifts
AFTER - BEFORE, their mean, sample sd and standard error, the paired t-test p, the exact
two-sided sign-flip p (every assignment of signs to the n shifts: the fraction of the
2^n whose |mean| is at least the observed one; its smallest value is 2 / 2^n), and the
mean shift in units of the sample sd of the BEFORE rows (the seed scatter of the first
preparation); a pair with a NaN in a column (no B maximum before the run's end) is left
out of that column's statistics::

    A=docs/reproduction/preparation
    python $A/paired_shifts.py $A/equilibrated_M0.csv \\
        --pair "seed 1 (20 tau)=seed 1, 1.01 diameters" "seed 2 (20 tau)=seed 2, 1 diameter" \\
        --columns rho_J Z_J Z_J_no_rattlers --out $A/paired_shifts_M0.csv
"""

import argparse
import csv
import itertools
from pathlib import Path

import numpy as np
from scipy.stats import ttest_rel

from openmm_rings.io import atomic_write_csv


def sign_flip_p(shifts):
    """Exact two-sided sign-flip p of the mean of paired shifts, shape (n,), n <= 20."""
    shifts = np.asarray(shifts, dtype=float)
    signs = np.array(list(itertools.product((1.0, -1.0), repeat=len(shifts))))
    return float(np.mean(np.abs(signs @ shifts) >= abs(shifts.sum()) * (1 - 1e-12)))


def shift_row(column, before, after):
    """One output row: the shifts of ``column`` between paired values, shapes (n,).

    A pair with a NaN on either side (a run without that number, e.g. no B maximum
    before its end) is left out of the statistics; its shift is written as nan and
    ``n`` counts the pairs kept.
    """
    before, after = np.asarray(before, dtype=float), np.asarray(after, dtype=float)
    every = after - before
    kept = np.isfinite(every)
    before, after, shifts = before[kept], after[kept], every[kept]
    n = len(shifts)
    sd = float(shifts.std(ddof=1)) if n > 1 else float("nan")
    scatter = float(before.std(ddof=1)) if n > 1 else float("nan")
    return {"column": column, "n": n, "shifts": ";".join(f"{s:.6g}" for s in every),
            "mean_before": float(before.mean()), "mean_after": float(after.mean()),
            "mean_shift": float(shifts.mean()), "sd_shift": sd, "se_shift": sd / np.sqrt(n),
            "t_p": float(ttest_rel(after, before).pvalue) if n > 1 else float("nan"),
            "sign_flip_p": sign_flip_p(shifts), "sd_before": scatter,
            "shift_in_sd_before": float(shifts.mean()) / scatter}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("table", type=Path, help="a first_compressions.py table")
    parser.add_argument("--pair", nargs="+", required=True, metavar="BEFORE=AFTER",
                        help="run labels of one seed's two preparations")
    parser.add_argument("--columns", nargs="+", required=True)
    parser.add_argument("--out", type=Path, required=True)
    args = parser.parse_args(argv)
    rows = {r["run"]: r for r in csv.DictReader(open(args.table))}
    pairs = [p.split("=", 1) for p in args.pair]
    if any(len(pair) != 2 for pair in pairs):
        parser.error("--pair: give each pair as BEFORE=AFTER")
    for label in (label for pair in pairs for label in pair):
        if label not in rows:
            parser.error(f"--pair: no run {label!r} in {args.table} (runs: {sorted(rows)})")
    for column in args.columns:
        if column not in next(iter(rows.values())):
            parser.error(f"--columns: no column {column!r} in {args.table}")
    out = [shift_row(c, [float(rows[b][c]) for b, _ in pairs],
                     [float(rows[a][c]) for _, a in pairs]) for c in args.columns]
    atomic_write_csv(args.out, out)
    for r in out:
        print(f"{r['column']}: shifts {r['shifts']}; mean {r['mean_shift']:+.4g} +- "
              f"{r['se_shift']:.2g} (se), {r['shift_in_sd_before']:+.2f} sd of the first "
              f"preparation; t p {r['t_p']:.3f}, sign-flip p {r['sign_flip_p']:.3f}")


if __name__ == "__main__":
    main()
