"""Voronoi order of first compressions at their start, at jamming and at their end.

Issue 18, item 1: at 100 rings, rho_J and Z_J of a first compression scatter over starts
by more than a long preparation moves them. Does the order of the packing account for
it? For each run (its directory with ``trajectory.nc``, and its ``openmm-rings analyze``
tables), this gives the Voronoi defect content N_def = sum |6 - z| / 2 over the rings'
grid-Voronoi cells (as ``defects.csv``; SPEC section 6) at the quenched start (frame 0),
at the jamming step (the frame
``jamming.csv`` names for the first leg: ``output.jamming_frames``) and at the last
frame of the first compression, next to rho_J, Z_J with and without rattlers and rho_b;
then, per group of runs (``--groups``, e.g. the system), Spearman's rank correlation of
rho_J and Z_J with N_def at the start and at jamming.

A packing that jams late also has more steps to order in, so N_def at jamming alone
cannot say whether the order comes first. ``--below`` names, per run, a retake of its
first compression from the same quenched state to a density below every rho_J of the
group, with frames at ``--densities`` (``protocols/100rings/sweep_order_below_jamming.yaml``;
``-`` for none): its N_def at each of those densities is a column ``N_def_<rho>``,
correlated with rho_J and Z_J as the others. The retake must have taken the source's
steps: a row of its ``observables.csv`` whose energy or pressure differs from the source's is an
error, since its frames would then belong to another path::

    L=docs/reproduction/live; A=docs/reproduction
    python $A/preparation/order_at_jamming.py \\
        $L/seeds_100/seed-1_system-M0=$A/seeds_100/seed-1_system-M0 \\
        $L/equilibrated_M0=$A/preparation/equilibrated_M0 \\
        --labels "seed 1 (20 tau)" "seed 1 (1.01 diameters)" --groups M0 M0 \\
        --below runs/below_jamming/seeds/seed-1_system-M0 - --densities 0.095 0.100 \\
        --out $A/preparation/order_at_jamming.csv

An entry is ``RUN`` (tables in ``RUN/analysis``) or ``RUN=TABLES``. ``--keep TABLE``
starts from the rows of an earlier output (their retakes were checked when it was
written) and adds the runs given, so one new run does not need every retake again. Each
correlation is printed with two p-values: scipy's t approximation and the two-sided
permutation p, exact (every pairing of the ranks) for groups of up to 10 runs, from a
million seeded random pairings above that.
"""

import argparse
import csv
import itertools
from pathlib import Path

import numpy as np
from scipy.stats import rankdata, spearmanr

from openmm_rings.io import atomic_write_csv
from openmm_rings.results.rundir import RunDirectory
from openmm_rings.results.structure import FrameStructures


def row(entry, label, group, below=None, densities=()):
    """The order row of one ``RUN`` or ``RUN=TABLES`` entry.

    ``below`` (a retake's run directory, or None) gives the ``N_def_<rho>`` columns, one
    per density of ``densities``.
    """
    path, _, tables = entry.partition("=")
    path = Path(path)
    tables = Path(tables) if tables else path / "analysis"
    jamming = next(r for r in csv.DictReader(open(tables / "jamming.csv")) if r["leg"] == "0")
    branch = next(csv.DictReader(open(tables / "branches.csv")))  # the first compression
    run = RunDirectory(path)
    structures = FrameStructures(run)
    out = {"run": label, "group": group, "rho_J": float(jamming["rho_J"]),
            "Z_J": float(jamming["Z"]), "Z_J_no_rattlers": float(jamming["Z_2"]),
            "rho_b": float(branch["rho_b"]),
            "N_def_start": structures(0).defect_content,
            "N_def_J": structures(int(jamming["frame"])).defect_content,
            "N_def_end": structures(run.frames_of_leg(run.first_compression)[-1]).defect_content,
            "rings": run.n_rings}
    if below is not None:
        out |= below_jamming(run, RunDirectory(below), densities)
    return out


def below_jamming(source, retake, densities):
    """``{"N_def_<rho>": N_def}`` of ``retake``'s first-compression frames at ``densities``.

    Raises
    ------
    ValueError
        If ``retake`` left ``source``'s steps (a row's E or P differs) or holds no frame
        within half a grid step of one of ``densities``.
    """
    steps = min(retake.n_rows, source.n_rows)
    mine, theirs = retake.observables, source.observables
    same = mine["step"][:steps] == theirs["step"][:steps]
    for key in ("E", "P"):
        same &= mine[key][:steps] == theirs[key][:steps]
    # The retake's last row may be a part step to its schedule's end, off the grid.
    same[-1] |= not np.isclose(mine["rho"][steps - 1], theirs["rho"][steps - 1], rtol=1e-12)
    if not same.all():
        raise ValueError(f"{retake.path} leaves the steps of {source.path} at row "
                         f"{int(np.argmin(same))}: its frames are of another path")
    structures = FrameStructures(retake)
    out = {}
    for rho in densities:
        found = [f for f, leg in retake.frames_at_density(rho) if leg == retake.first_compression]
        if not found:
            raise ValueError(f"{retake.path} has no frame at rho = {rho} in its first "
                             "compression (output.densities)")
        out[f"N_def_{rho:.3f}"] = structures(found[0]).defect_content
    return out


def paired_columns(rows):
    """``(group, order, value, x, y)`` for every correlation :func:`correlations` takes.

    Per group of three or more runs: order ``N_def_start``, ``N_def_J`` and each
    ``N_def_<rho>`` that every run of the group has (its column ``x``), against value
    ``rho_J``, ``Z_J`` and ``Z_J_no_rattlers`` (``y``), one entry per run.
    """
    for group in dict.fromkeys(r["group"] for r in rows):
        mine = [r for r in rows if r["group"] == group]
        if len(mine) < 3:
            continue
        for order in [k for k in mine[0] if k.startswith("N_def") and k != "N_def_end"
                      and all(k in r for r in mine)]:
            for key in ("rho_J", "Z_J", "Z_J_no_rattlers"):
                yield group, order, key, [r[order] for r in mine], [r[key] for r in mine]


def correlations(rows):
    """Spearman's rho of rho_J and Z_J with N_def, per group of three or more runs.

    Returns
    -------
    dict
        ``{group: {(order, value): rho}}`` over :func:`paired_columns`.
    """
    out = {}
    for group, order, key, x, y in paired_columns(rows):
        out.setdefault(group, {})[(order, key)] = float(spearmanr(x, y).statistic)
    return out


EXACT_UP_TO = 10
"""Largest group whose permutation p enumerates every pairing (10! = 3,628,800)."""
RANDOM_PAIRINGS = 1_000_000
"""Random pairings (seeded) that estimate the permutation p of a larger group."""


def permutation_p(x, y, exact_up_to=EXACT_UP_TO, pairings=RANDOM_PAIRINGS, seed=0):
    """Two-sided permutation p of Spearman's rho of ``x`` and ``y``.

    For n <= ``exact_up_to``, the fraction of the n! pairings of the ranks whose |rho| is
    at least the observed one (exact); above it, (k + 1) / (m + 1) over m = ``pairings``
    random pairings drawn with ``seed``, k of them at least as extreme (an estimate with
    standard error ~sqrt(p / m), never 0). Ties keep their average ranks.

    Returns
    -------
    tuple (float, str) or None
        The p and ``"exact"`` or ``"random"``; None where rho is undefined (a constant
        column).
    """
    rx, ry = rankdata(x), rankdata(y)
    rx, ry = rx - rx.mean(), ry - ry.mean()
    scale = np.sqrt((rx**2).sum() * (ry**2).sum())
    if scale == 0.0:
        return None
    observed = abs(rx @ ry) / scale - 1e-12
    exact = len(x) <= exact_up_to
    count = total = 0
    for block in pairing_blocks(ry, None if exact else pairings, seed):
        count += int(np.sum(np.abs(block @ rx) / scale >= observed))
        total += len(block)
    return (count / total, "exact") if exact else ((count + 1) / (total + 1), "random")


def pairing_blocks(ranks, pairings, seed):
    """Blocks of reorderings of ``ranks``, shape (k, n) each: all n! of them in blocks of
    500,000 where ``pairings`` is None, else ``pairings`` random ones drawn with ``seed``
    in blocks of 100,000."""
    if pairings is None:
        permutations = itertools.permutations(ranks)
        while block := list(itertools.islice(permutations, 500_000)):
            yield np.array(block)
        return
    rng = np.random.default_rng(seed)
    for start in range(0, pairings, 100_000):
        yield rng.permuted(np.tile(ranks, (min(100_000, pairings - start), 1)), axis=1)


def kept_rows(table):
    """The rows of an earlier output, its numbers as written and empty cells dropped."""
    def number(text):
        return int(text) if text.lstrip("-").isdigit() else float(text)

    return [{k: v if k in ("run", "group") else number(v) for k, v in r.items() if v != ""}
            for r in csv.DictReader(open(table))]


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs", nargs="+", metavar="RUN[=TABLES]")
    parser.add_argument("--labels", nargs="+", required=True)
    parser.add_argument("--groups", nargs="+", required=True)
    parser.add_argument("--below", nargs="+", metavar="RETAKE",
                        help="per run, its retake below jamming, or - for none")
    parser.add_argument("--densities", nargs="+", type=float, default=[0.100],
                        help="the retakes' frame densities to read N_def at")
    parser.add_argument("--keep", type=Path, metavar="TABLE",
                        help="an earlier output whose rows come first")
    parser.add_argument("--out", type=Path, required=True)
    args = parser.parse_args(argv)
    below = args.below or ["-"] * len(args.runs)
    if not len(args.runs) == len(args.labels) == len(args.groups) == len(below):
        parser.error("give one label, one group and (with --below) one retake per run")
    rows = kept_rows(args.keep) if args.keep else []
    twice = {(r["group"], r["run"]) for r in rows} & set(zip(args.groups, args.labels, strict=True))
    if twice:
        parser.error(f"--keep {args.keep} already has {sorted(twice)}")
    rows += [row(entry, label, group, None if retake == "-" else retake, args.densities)
             for entry, label, group, retake in zip(args.runs, args.labels, args.groups,
                                                    below, strict=True)]
    fields = list(dict.fromkeys(k for r in rows for k in r))
    atomic_write_csv(args.out, rows, fieldnames=fields)
    for r in rows:
        print(f"{r['group']} {r['run']}: rho_J {r['rho_J']:.4f} Z_J {r['Z_J']:.2f} "
              f"({r['Z_J_no_rattlers']:.2f}) N_def {r['N_def_start']:g} / "
              f"{r['N_def_J']:g} / {r['N_def_end']:g}")
    for group, order, key, x, y in paired_columns(rows):
        result, permuted = spearmanr(x, y), permutation_p(x, y)
        print(f"{group}: Spearman {key} ~ {order} {result.statistic:+.2f} (p {result.pvalue:.3f}"
              + (f", {permuted[1]} {permuted[0]:.3f})" if permuted else ")"))


if __name__ == "__main__":
    main()
