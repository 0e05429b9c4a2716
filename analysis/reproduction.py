"""The reproduction report's numbers: analyze the reduced runs, tabulate ours beside the paper's.

Runs ``openmm-rings analyze`` on every run directory found under RUNS (named after the
protocols in ``protocols/reduced/``: ``RUNS/fig1_compression_M0`` ...), copies each
run's resolved protocol, status and observables (as of its checkpoint) next to its
tables and figures, and writes ``numbers.csv`` and ``numbers.md``: one row per quantity
the paper states, with the run it comes from, its size and seed, and the memory tests
of the Fig. 4 runs (each leg against the last earlier one from the same density,
compared where both ran). Missing runs give empty rows.

    python analysis/reproduction.py runs/reduced --out docs/reproduction

With ``--seeds SWEEP ...`` every run of those sweep directories adds its first
compression's rho_J and Z_J (all rings, and without rattlers where it kept a frame at
rho_J), and, where it ends jammed, the density from which it stays jammed and Z at
P = 1e-3 (:func:`openmm_rings.analysis.held_jamming`, from its observables) as rows of
their own, with its size and seed: one row per system and seed.
``sizes.csv`` (and the size table of ``numbers.md``) gathers these rows, the main runs'
included, into a mean, a standard deviation over seeds and a seed count per quantity,
system and ring count. A sweep run (a run
directory: it holds its topology) is analyzed (no figures) into ``--out/SWEEP/RUN`` with
its small files; a folder of such copies (``docs/reproduction/jamming_seeds``) is read as
it is.

With ``--keep``, runs analyzed into --out before and not under RUNS stay in the tables
(from their copies there); a figure that needs such a run is not redrawn, and its line
in ``commands.txt`` is kept. ``--only RUN ...`` analyzes just those runs of RUNS and keeps
every other one the same way (re-analysing a few runs without redoing the rest).

``--facts RUN ...`` (run directories, or folders of them) adds each run's facts alone to
``facts.json`` as ``FOLDER/RUN``: size, seed, steps, unconverged steps, minimizer wall
time, status and, for a prepared start, its ``equilibration.json`` (the centre travel
reached, dynamics wall time). No tables are copied and no rows written: this is the
index of the runs that the report's text and side tables use (equilibrated starts,
minimizer comparisons, runs still going).
"""

import argparse
import csv
import json
import math
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np

from openmm_rings.analysis import held_jamming, interior_peak
from openmm_rings.io import atomic_write_csv
from openmm_rings.io.layout import (
    EQUILIBRATION_FILE,
    FORK_FILE,
    OBSERVABLES_FILE,
    STATUS_FILE,
    TOPOLOGY_FILE,
)
from openmm_rings.protocol.prepare import build_assembly, load_protocol
from openmm_rings.results import TABLES as REGISTRY
from openmm_rings.results import RunDirectory
from openmm_rings.results.run_analysis import analyze

SYSTEMS = ("M0", "K30", "P30")
CYCLE_RUNS = {
    "M0": ("fig2_cycles_M0_limit", "fig2_cycles_M0"),
    "K30": ("fig3_cycles_K30",),
    "P30": ("fig3_cycles_P30",),
}
"""Each system's cycle runs, the preferred first: the run toward the limit cycle (a fork
of the two-cycle run, so it holds the same first cycles) when present."""
FIRST_COMPRESSION_RUNS = {
    "M0": ("fig1_compression_M0", "fig2_cycles_M0", "fig2_cycles_M0_jammed",
           "fig1_compression_M0_jamming"),
    "K30": ("fig1_compression_K30", "fig3_cycles_K30", "fig4a_alternating_K30",
            "fig4b_overdrive_K30"),
    "P30": ("fig1_compression_P30", "fig3_cycles_P30", "fig4c_nested_P30",
            "fig4d_overdrive_subcycle_P30"),
}
"""Runs whose first compression is the same (same system, seed and grid; bit-identical
where compared), in order of preference; the rattler counts need a frame at rho_J, which
only the memory runs (a frame per step) keep."""
PAPER = {
    ("Z_J, first compression", "M0"): 3.334,
    ("Z_J, first compression", "K30"): 3.435,
    ("Z_J, first compression", "P30"): 3.425,
    ("rho_J, last cycle", "M0"): 0.1059,
    ("rho_b, last cycle", "M0"): 0.1091,
    ("rho_J, last cycle", "K30"): 0.1040,
    ("rho_b, last cycle", "K30"): 0.1118,
    ("rho_J, last cycle", "P30"): 0.0929,
    ("rho_b, last cycle", "P30"): 0.1012,
    ("rho_b - rho_J, first cycle", "M0"): 0.0140,
    ("cycles to the limit cycle", "M0"): 40,
    ("f_b at rho_t, last two cycles", "K30"): 0.001,
    ("f_b at rho_t, last two cycles", "P30"): 0.006,
    ("<dr^2>/<R_g^2> at rho_t, last two cycles", "K30"): 0.2,
    ("<dr^2>/<R_g^2> at rho_t, last two cycles", "P30"): 0.2,
    ("min dP, last cycle", "M0"): -0.002,
    ("min dP, last cycle", "K30"): -0.02,
    ("min dP, last cycle", "P30"): -0.02,
}
"""(quantity, system) -> the paper's value (polydisperse dP: "an order of magnitude
larger" than M0's, entered as -0.02)."""
QUANTITIES = (
    "Z_J, first compression",
    "rho_J, first compression",
    "rho_b, first compression",
    "rho at max B, first compression",
    "rattlers at rho_J, first compression",
    "rattler fraction at rho_J, first compression",
    "Z_J without rattlers, first compression",
    "rho_J held, first compression",
    "Z at P = 1e-3, first compression",
    "rho_J, first cycle",
    "rho_b, first cycle",
    "rho_b - rho_J, first cycle",
    "rho_J, last cycle",
    "rho_b, last cycle",
    "cycles to the limit cycle",
    "f_b at rho_t, last two cycles",
    "<dr^2>/<R_g^2> at rho_t, last two cycles",
    "min dP, last cycle",
    "rho at min dP, last cycle",
)
"""Rows of the numbers table, in order."""
SIZE_QUANTITIES = (
    "rho_J, first compression",
    "Z_J, first compression",
    "Z_J without rattlers, first compression",
    "rattler fraction at rho_J, first compression",
    "rho_J held, first compression",
    "Z at P = 1e-3, first compression",
    "rho_b, first compression",
    "rho at max B, first compression",
)
"""Quantities measured on many seeds: ``sizes.csv`` gives their seed statistics."""
SIZE_LABELS = {
    "rho_J, first compression": "rho_J (first P > P_J)",
    "Z_J, first compression": "Z_J, all rings",
    "Z_J without rattlers, first compression": "Z_J without rattlers",
    "rattler fraction at rho_J, first compression": "rattlers at rho_J (fraction of rings)",
    "rho_J held, first compression": "rho_J, jammed for good",
    "Z at P = 1e-3, first compression": "Z at P = 1e-3, all rings",
    "rho_b, first compression": "rho_b (largest chi_a past rho_J)",
    "rho at max B, first compression": "rho at the B maximum",
}
"""Row names of the size table (:func:`size_table`)."""
FIGURES = (
    ("fig1", [("fig1_compression_M0", "fig2_cycles_M0"),
              ("fig1_compression_K30", "fig3_cycles_K30"),
              ("fig1_compression_P30", "fig3_cycles_P30")], []),
    ("fig2", [("fig2_cycles_M0_limit", "fig2_cycles_M0")],
     ["--compare", "fig2_cycles_M0_jammed"]),
    ("fig3", ["fig3_cycles_K30", "fig3_cycles_P30"], []),
    ("fig4", ["fig4a_alternating_K30", "fig4b_overdrive_K30", "fig4b_overdrive_K30_train2",
              "fig4c_nested_P30", "fig4d_overdrive_subcycle_P30"], []),
    ("fig5", [("fig2_cycles_M0_limit", "fig2_cycles_M0"), "fig3_cycles_K30", "fig3_cycles_P30"],
     []),
)
"""Figure script, its runs, extra arguments (naming runs); runs that are missing are left
out, and a figure with none of its runs is not drawn. A tuple of runs means the first one
present (a cycle run starts with the same first compression as the Fig. 1 run, up to its
rho_t)."""
COPIED = ("protocol.yaml", "status.json")
COPIED_IF_PRESENT = (FORK_FILE,)
"""Copied when the run has them (a run started with ``--from``)."""
TABLES = ("branches", "cycles", "stroboscopic", "defects", "memory", "jamming")
"""The analysis tables the numbers come from (names in :data:`openmm_rings.results.TABLES`)."""


def read_csv(path):
    """Rows of a CSV table as dicts of floats (text kept where not a number)."""
    if not path.is_file():
        return []
    with open(path) as handle:
        return [{k: _number(v) for k, v in row.items()} for row in csv.DictReader(handle)]


def _number(text):
    try:
        return float(text)
    except ValueError:
        return text


def analyze_run(path, out, figures=True):
    """Analyze one run into ``out`` and copy its small files there; the run's facts."""
    out.mkdir(parents=True, exist_ok=True)
    analyze(path, out=out, figures=figures)
    for name in COPIED:
        shutil.copy2(path / name, out / name)
    for name in COPIED_IF_PRESENT:
        if (path / name).exists():
            shutil.copy2(path / name, out / name)
    run = RunDirectory(path)
    # as of the checkpoint, like the analysis: a stopped run's rows past it are not kept
    lines = (path / OBSERVABLES_FILE).read_text(encoding="ascii").split("\n")
    (out / OBSERVABLES_FILE).write_text("\n".join(lines[: run.n_rows + 1]) + "\n", encoding="ascii")
    observables = run.observables
    return {
        "n_rings": run.n_rings,
        "monomers": int(run.ring_sizes.sum()),
        "seed": run.protocol["system"]["seed"],
        "steps": int(observables["step"][-1]),
        "unconverged": int(np.sum(~observables["converged"])),
        "wall_s": float(np.sum(observables["wall_s"])),
        "status": run.status,
    }


def numbers(tables, facts):
    """(quantity, system) -> (value, run name) from the runs' tables."""
    found = {}

    def put(quantity, system, run, value):
        if run in tables and value is not None and not _missing(value):
            found[(quantity, system)] = (value, run)

    for system in SYSTEMS:
        run = _first((f"fig1_compression_{system}", *CYCLE_RUNS[system]), tables.__contains__)
        first = tables.get(run, {}).get("branches", [])[:1]
        if first:
            put("Z_J, first compression", system, run, first[0]["Z_J"])
            put("rho_J, first compression", system, run, first[0]["rho_J"])
            put("rho_b, first compression", system, run, first[0]["rho_b"])
            put("rho at max B, first compression", system, run, first[0]["rho_B_max"])
            for quantity, value in _held_rows(tables[run]["observables"]):
                put(quantity, system, run, value)
        counted = [
            (name, row) for name in FIRST_COMPRESSION_RUNS[system]
            for row in tables.get(name, {}).get("jamming", [])[:1]
            if row["leg"] == 0 and row["frame"] >= 0
        ]
        if counted:
            name, row = counted[0]
            put("rattlers at rho_J, first compression", system, name, row["rattlers_2"])
            put("rattler fraction at rho_J, first compression", system, name,
                row["rattlers_2"] / facts[name]["n_rings"])
            put("Z_J without rattlers, first compression", system, name, row["Z_2"])
        run = _first(CYCLE_RUNS[system], tables.__contains__)
        cycles = tables.get(run, {}).get("cycles", [])
        if cycles:
            head, last = cycles[0], cycles[-1]
            put("rho_J, first cycle", system, run, head["rho_J"])
            put("rho_b, first cycle", system, run, head["rho_b"])
            put("rho_b - rho_J, first cycle", system, run, head["rho_b"] - head["rho_J"])
            put("rho_J, last cycle", system, run, last["rho_J"])
            put("rho_b, last cycle", system, run, last["rho_b"])
            put("min dP, last cycle", system, run, last["dP_min"])
            put("rho at min dP, last cycle", system, run, last["rho_at_dP_min"])
            put("cycles to the limit cycle", system, run,
                _cycles_to_limit(facts[run]["status"], len(cycles)))
        strobe = [r for r in tables.get(run, {}).get("stroboscopic", []) if r["direction"] == 1]
        if strobe:
            rho_t = max(r["rho_turn"] for r in strobe)
            last = [r for r in strobe if r["rho_turn"] == rho_t][-1]
            put("f_b at rho_t, last two cycles", system, run, last["f_b"])
            put("<dr^2>/<R_g^2> at rho_t, last two cycles", system, run, last["msd_over_rg2"])
    return found


def _cycles_to_limit(status, complete):
    """The cycle its ``until`` rule stopped at, else ``"> n (cap)"`` for a run that ran
    out of cycles and ``"> n (not finished)"`` for one stopped or still going."""
    reached = list(status.get("limit_cycles", {}).values())
    if reached and reached[0] > 0:
        return reached[0]
    why = "cap" if status.get("status") == "done" else "not finished"
    return f"> {complete} ({why})"


def _missing(value):
    return isinstance(value, float) and math.isnan(value)


def seed_runs(folders, out, analyze_runs=True):
    """Facts and first-compression rows of every run in the sweep directories ``folders``.

    Returns
    -------
    facts : dict
        ``"SWEEP/RUN"`` -> the run's facts (as :func:`analyze_run`'s).
    rows : list of dict
        Rows of ``numbers.csv``, from the runs that are done: "rho_J, first compression"
        and "Z_J, first compression" of each run, "Z_J without rattlers, first
        compression" and "rattler fraction at rho_J, first compression" (2-core rattlers
        over rings) where its first jamming has a frame, and, where its first
        compression ends jammed, "rho_J held, first compression" (the onset from which
        P stays above P_J) and "Z at P = 1e-3, first compression" (``jamming.csv``'s
        ``Z_P_ref``, NaN when unbracketed), and "rho_b, first compression" (chi_a rule)
        and "rho at max B, first compression" where they lie
        :data:`~openmm_rings.analysis.PEAK_MARGIN` before the run's last density. A
        system, seed and size that an earlier folder gave is not repeated (a sweep taken
        further by forks holds the same first compression).
    """
    facts, rows, given = {}, [], set()
    for folder in folders:
        mine = set()
        runs = _run_dirs(folder)
        for path in runs:
            name, copy = f"{folder.name}/{path.name}", out / folder.name / path.name
            if analyze_runs and (path / TOPOLOGY_FILE).is_file():  # a run, not a copy
                print(f"analyzing {path}", flush=True)
                analyze_run(path, copy, figures=False)
            facts[name] = fact = _facts_of_copy(copy)
            onsets = [r for r in read_csv(copy / "jamming.csv") if r["leg"] == 0]
            # a run still going has no final held onset or B maximum yet: finished runs only
            if not onsets or fact["status"].get("status") != "done":
                continue
            same = (fact["system"], fact["seed"], _size(fact))
            if same in given:  # an earlier folder gave this system, seed and size
                continue
            mine.add(same)
            first = onsets[0]
            values = [("rho_J, first compression", first["rho_J"]),
                      ("Z_J, first compression", first["Z"])]
            if first["frame"] >= 0:
                values.append(("Z_J without rattlers, first compression", first["Z_2"]))
                values.append(("rattler fraction at rho_J, first compression",
                               first["rattlers_2"] / fact["n_rings"]))
            values += _held_rows(read_csv(copy / OBSERVABLES_FILE))
            values += _buckling_rows(read_csv(copy / "branches.csv")[:1])
            for quantity, value in values:
                rows.append({
                    "quantity": quantity, "system": fact["system"],
                    "paper": PAPER.get((quantity, fact["system"]), ""), "ours": value,
                    "run": name, "size": _size(fact), "seed": fact["seed"]})
        given |= mine
    return facts, rows


def _held_rows(observables):
    """("rho_J held, first compression", rho) and ("Z at P = 1e-3, first compression", Z)
    of the first compression (leg 0 of ``observables.csv`` rows), by
    :func:`openmm_rings.analysis.held_jamming`: from the observables, so copies analyzed
    before ``jamming.csv`` had its ``held`` row give them too; none if it ends unjammed."""
    leg = [r for r in observables if r["leg"] == 0]
    if len(leg) < 2:
        return []
    rho_held, _, z_ref = held_jamming(*([r[k] for r in leg] for k in ("rho", "P", "Z")))
    if _missing(rho_held):
        return []
    return [("rho_J held, first compression", rho_held),
            ("Z at P = 1e-3, first compression", z_ref)]


def _buckling_rows(first):
    """("rho_b, first compression", chi_a rule) and ("rho at max B, first compression")
    from the first ``branches.csv`` row, each only where
    :func:`openmm_rings.analysis.interior_peak` keeps it: a maximum at or near the
    branch's last density is where the run stopped, not a buckling density."""
    if not first:
        return []
    row = first[0]
    values = [(quantity, interior_peak(row[key], row["rho_end"])) for quantity, key in (
        ("rho_b, first compression", "rho_b"), ("rho at max B, first compression", "rho_B_max"))]
    return [(quantity, value) for quantity, value in values if not math.isnan(value)]


def _facts_of_copy(copy):
    """A run's facts from its copied protocol, status and observables."""
    protocol = load_protocol(copy / "protocol.yaml")
    observables = read_csv(copy / OBSERVABLES_FILE)
    status = json.loads((copy / STATUS_FILE).read_text())
    return {
        "system": protocol["system"]["parameter_set"],
        "n_rings": protocol["system"]["n_rings"],
        "monomers": build_assembly(protocol).n_monomers,
        "seed": protocol["system"]["seed"],
        "steps": int(observables[-1]["step"]) if observables else 0,
        "unconverged": sum(r["converged"] != "True" for r in observables),
        "wall_s": float(sum(r["wall_s"] for r in observables)),
        "status": status,
    }


def fact_runs(paths):
    """Facts of run directories that give no table of their own.

    Parameters
    ----------
    paths : list of Path
        Run directories (holding ``observables.csv``), or folders of them.

    Returns
    -------
    dict
        ``"FOLDER/RUN"`` (a run's folder and its own name) -> its facts (as
        :func:`analyze_run`'s), with ``"equilibration"``: the run's ``equilibration.json``
        record where it has one.

    Raises
    ------
    ValueError
        If a path is neither a run directory nor a folder holding one.
    """
    facts = {}
    for path in paths:
        if (path / OBSERVABLES_FILE).is_file():
            runs = [path]
        else:
            runs = _run_dirs(path) if path.is_dir() else []
        if not runs:
            raise ValueError(f"--facts: {path} is neither a run directory nor a folder of "
                             f"run directories (none holds {OBSERVABLES_FILE})")
        for run in runs:
            fact = _facts_of_copy(run)
            if (run / EQUILIBRATION_FILE).is_file():
                fact["equilibration"] = json.loads((run / EQUILIBRATION_FILE).read_text())
            facts[f"{Path(os.path.abspath(run)).parent.name}/{run.name}"] = fact
    return facts


def _run_dirs(folder):
    """The run directories (holding ``observables.csv``) in the directory ``folder``, sorted."""
    return sorted(p for p in folder.iterdir() if (p / OBSERVABLES_FILE).is_file())


def _size(fact):
    return f"{fact['n_rings']} rings, {fact['monomers']} monomers"


def size_rows(rows):
    """Seed statistics of the :data:`SIZE_QUANTITIES` rows of ``numbers.csv``, per size.

    Parameters
    ----------
    rows : list of dict
        ``numbers.csv`` rows (``quantity, system, paper, ours, run, size, seed``).

    Returns
    -------
    list of dict
        One per quantity, system and ring count with a value: ``quantity, system, rings,
        seeds`` (how many), ``mean``, ``sd`` (sample standard deviation over seeds, NaN
        for one), ``paper``, ``values`` (``seed:value``, ';'-joined). A seed counts once
        (its first row: the main runs' come before the sweeps').
    """
    groups = _by_seed(rows)
    out = []
    for quantity, system, rings in sorted(groups, key=lambda k: (
            SIZE_QUANTITIES.index(k[0]), SYSTEMS.index(k[1]), k[2])):
        by_seed = groups[quantity, system, rings]
        values = list(by_seed.values())
        mean = math.fsum(values) / len(values)
        sd = (math.sqrt(math.fsum((v - mean) ** 2 for v in values) / (len(values) - 1))
              if len(values) > 1 else float("nan"))
        out.append({"quantity": quantity, "system": system, "rings": rings,
                    "seeds": len(values), "mean": mean, "sd": sd,
                    "paper": PAPER.get((quantity, system), ""),
                    "values": ";".join(f"{k}:{v:.4g}" for k, v in sorted(by_seed.items()))})
    return out


def _by_seed(rows):
    """``(quantity, system, rings) -> {seed: value}`` of the :data:`SIZE_QUANTITIES` rows
    of ``numbers.csv`` that have a value; a seed counts once (its first row)."""
    groups = {}
    for r in rows:
        if r["quantity"] in SIZE_QUANTITIES and r["size"] and r["ours"] != "":
            value = float(r["ours"])  # numbers.csv as read back holds strings
            if not math.isnan(value):
                key = (r["quantity"], r["system"], int(r["size"].split()[0]))
                groups.setdefault(key, {}).setdefault(int(r["seed"]), value)
    return groups


def seed_table(rows, rings):
    """The per-seed values behind one column of the size table, as markdown lines: a row
    per system and seed, a column per :data:`SIZE_QUANTITIES` entry (empty where the run
    gives none), with the digits of :func:`size_table`.

    ``docs/reproduction.md`` quotes these lines as they are (a test checks it).

    Parameters
    ----------
    rows : list of dict
        ``numbers.csv`` rows.
    rings : int
        The ring count.
    """
    groups = _by_seed(rows)
    lines = ["| system | seed | " + " | ".join(SIZE_LABELS[q] for q in SIZE_QUANTITIES) + " |",
             "|---|---|" + "---|" * len(SIZE_QUANTITIES)]
    for system in SYSTEMS:
        seeds = sorted({seed for (q, s, n), by in groups.items() if (s, n) == (system, rings)
                        for seed in by})
        for seed in seeds:
            cells = []
            for quantity in SIZE_QUANTITIES:
                value = groups.get((quantity, system, rings), {}).get(seed)
                cells.append("" if value is None else f"{value:.{_digits(quantity)}f}")
            lines.append(f"| {system} | {seed} | " + " | ".join(cells) + " |")
    return lines


def _digits(quantity):
    """Decimals of a size- or seed-table cell: four for densities, two for the rest."""
    return 4 if quantity.startswith("rho") else 2


def size_table(rows):
    """The size table as markdown lines: a row per quantity and system, a column per ring
    count, each cell ``mean +- sd (seeds)`` (``value (1)`` for one seed).

    ``docs/reproduction.md`` quotes these lines as they are (a test checks it). rho
    quantities have four decimals, contact numbers two, and sd as many as its mean.

    Parameters
    ----------
    rows : list of dict
        :func:`size_rows`.
    """
    rings = sorted({r["rings"] for r in rows})
    lines = ["| first compression | system | " + " | ".join(f"{n} rings" for n in rings)
             + " | paper (1000 rings) |", "|---|---|" + "---|" * (len(rings) + 1)]
    cells = {}
    for r in rows:
        digits = _digits(r["quantity"])
        mean = f"{r['mean']:.{digits}f}"
        sd = "" if math.isnan(r["sd"]) else f" +- {r['sd']:.{digits}f}"
        cells.setdefault((r["quantity"], r["system"]), {})[r["rings"]] = (
            f"{mean}{sd} ({r['seeds']})", r["paper"])
    for (quantity, system), by_size in cells.items():
        paper = next(iter(by_size.values()))[1]
        lines.append(f"| {SIZE_LABELS[quantity]} | {system} | "
                     + " | ".join(by_size.get(n, ("", ""))[0] for n in rings)
                     + f" | {paper} |")
    return lines


def _size_lines(rows):
    return ["", "Sizes: the first-compression numbers over seeds (`sizes.csv`; mean +- "
            "sample standard deviation over seeds, the seed count in brackets).", "",
            *size_table(rows)]


def write_numbers(found, facts, out, memory=(), seeds=()):
    """``numbers.csv``, ``sizes.csv`` and ``numbers.md``: every paper quantity and every
    one we measured, then the ``seeds`` rows (:func:`seed_runs`), then the runs, then the
    sizes (:func:`size_rows`) and the seeds of the largest size (:func:`seed_table`),
    then the ``memory`` rows (:func:`memory_rows`) if any."""
    keys = [(q, s) for q in QUANTITIES for s in SYSTEMS if (q, s) in PAPER or (q, s) in found]
    rows = []
    for quantity, system in keys:
        value, run = found.get((quantity, system), ("", ""))
        fact = facts.get(run, {})
        rows.append({
            "quantity": quantity, "system": system,
            "paper": PAPER.get((quantity, system), ""),
            "ours": value, "run": run,
            "size": _size(fact) if fact else "",
            "seed": fact.get("seed", ""),
        })
    rows += seeds
    atomic_write_csv(out / "numbers.csv", rows)
    lines = ["| quantity | system | paper (N = 1000 rings) | ours | run | size, seed |",
             "|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['quantity']} | {r['system']} | {_text(r['paper'])} | "
                     f"{_text(r['ours'])} | {r['run'] or 'not run'} | "
                     f"{r['size']}{', seed ' + str(r['seed']) if r['size'] else ''} |")
    lines += ["", "| run | rings | monomers | seed | steps | not converged | minimizer wall (h) |",
              "|---|---|---|---|---|---|---|"]
    for run, fact in sorted(facts.items()):
        lines.append(f"| {run} | {fact['n_rings']} | {fact['monomers']} | {fact['seed']} | "
                     f"{fact['steps']} | {fact['unconverged']} | {fact['wall_s'] / 3600:.2f} |")
    sizes = size_rows(rows)
    if sizes:
        atomic_write_csv(out / "sizes.csv", sizes)
        lines += _size_lines(sizes)
        largest = max(r["rings"] for r in sizes)
        lines += ["", f"Seeds at {largest} rings (the values behind that column).", "",
                  *seed_table(rows, largest)]
    if memory:
        lines += _memory_lines(memory)
    (out / "numbers.md").write_text("\n".join(lines) + "\n")


def _text(value):
    if isinstance(value, float):
        return f"{value:.4g}"
    return str(value) if value != "" else "-"


def memory_rows(tables):
    """Each leg of the Fig. 4 runs against the last earlier leg of its direction that
    started at the same density (failing that, that ended at the same density), from
    their ``memory.csv``; one dict per pair."""
    rows = []
    for run in sorted(name for name in tables if name.startswith("fig4")):
        pairs = tables[run].get("memory", [])
        for b in sorted({int(r["branch_b"]) for r in pairs}):
            mine = [r for r in pairs if int(r["branch_b"]) == b]
            for key in ("rho_start", "rho_end"):
                same = [r for r in mine
                        if math.isclose(r[key + "_a"], r[key + "_b"], rel_tol=1e-9)]
                if same:
                    rows.append({"run": run, **max(same, key=lambda r: r["branch_a"])})
                    break
    return rows


def _memory_lines(rows):
    lines = ["", "Memory tests: each leg against the last earlier leg of its direction that",
             "started (failing that, ended) at the same density, on the densities both ran",
             "(every pair is in each run's `memory.csv`).", "",
             "| run | leg a | leg b | densities shared | rms dP | max abs dP | mean P_a |"
             " rms dP / mean P_a |", "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        leg = "{:.4g} -> {:.4g}"
        lines.append(
            f"| {r['run']} | {int(r['branch_a'])}: "
            f"{leg.format(r['rho_start_a'], r['rho_end_a'])} | {int(r['branch_b'])}: "
            f"{leg.format(r['rho_start_b'], r['rho_end_b'])} | {int(r['n_shared'])}, "
            f"{r['rho_low']:.4g}-{r['rho_high']:.4g} | {r['dP_rms']:.3g} | {r['dP_max']:.3g} | "
            f"{r['P_mean']:.3g} | {_text(r['relative_rms'])} |")
    return lines


def draw_figures(runs, out, kept=(), unanalyzed=()):
    """Run ``analysis/figN.py`` on the runs present; ``{figure: command}``, for the report.

    A figure is left as it is when, for one of its places, the first run there that is
    present or ``kept`` (taken from its copy in ``out``, not analyzed now) is a kept one,
    or one of ``unanalyzed`` (present, but neither analyzed now nor kept, so the tables
    say nothing of it): a stand-in further down the tuple does not replace it.
    """
    here = Path(__file__).parent
    commands = {}
    for name, wanted, extra in FIGURES:
        chosen = [_first(names, lambda run: (runs / run).is_dir() or run in kept)
                  for names in wanted]
        blocked = [run for run in chosen if run in kept]
        if blocked:
            print(f"{name}: left as it was; no run directory for {', '.join(blocked)}",
                  flush=True)
            continue
        blocked = [run for run in chosen if run in unanalyzed]
        if blocked:
            print(f"{name}: left as it was; {', '.join(blocked)} not analyzed now and "
                  f"without an earlier copy (name it in --only)", flush=True)
            continue
        present = [str(runs / run) for run in chosen if run is not None]
        if not present:
            continue
        options = [str(runs / v) if (runs / v).is_dir() else v for v in extra]
        if "--compare" in options and not (runs / extra[-1]).is_dir():
            options = []
        command = [sys.executable, str(here / f"{name}.py"), *present, *options, "--out", str(out)]
        print(" ".join(command[1:]), flush=True)
        subprocess.run(command, check=True)
        # as a user in the checkout types it: paths relative to where the script ran
        arguments = [os.path.relpath(a) if os.path.exists(a) else a for a in command[1:]]
        commands[name] = " ".join(["python", *arguments])
    return commands


def _first(names, test):
    """The first of ``names`` (one name or a tuple) that passes ``test``, else None."""
    names = (names,) if isinstance(names, str) else names
    return next((name for name in names if test(name)), None)


def _old_commands(out):
    """``{figure: command}`` of an earlier ``commands.txt`` in ``out``."""
    path = out / "commands.txt"
    lines = path.read_text().splitlines() if path.is_file() else []
    return {Path(line.split()[1]).stem: line for line in lines if line.strip()}


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("runs", type=Path, help="folder holding the run directories")
    p.add_argument("--out", type=Path, default=Path("docs/reproduction"))
    p.add_argument("--skip-analysis", action="store_true",
                   help="reuse the tables already under --out")
    p.add_argument("--keep", action="store_true",
                   help="keep the runs analyzed into --out before that RUNS does not hold")
    p.add_argument("--seeds", nargs="+", type=Path, default=[], metavar="SWEEP",
                   help="sweep directories (or folders of their copies under --out) whose "
                        "runs each add a Z_J row with their size and seed")
    p.add_argument("--facts", nargs="+", type=Path, default=[], metavar="RUN",
                   help="run directories, or folders of them, whose facts alone (no tables, "
                        "no rows) join facts.json as FOLDER/RUN")
    p.add_argument("--only", nargs="+", metavar="RUN",
                   help="analyze only these runs of RUNS and keep every other one from its "
                        "copy in --out, as --keep does (a figure that needs a kept run is "
                        "left as it was)")
    args = p.parse_args(argv)
    try:
        indexed = fact_runs(args.facts)
    except ValueError as error:
        p.error(str(error))
    held = _run_dirs(args.runs)
    present = {path.name for path in held}
    if args.only:
        unknown = sorted(set(args.only) - present)
        if unknown:
            p.error(f"--only: no run directory {', '.join(unknown)} under {args.runs}; "
                    f"allowed: {', '.join(path.name for path in held)}")
        held = [path for path in held if path.name in args.only]
    tables, facts = {}, {}
    kept = _kept_runs(held, args.out) if args.keep or args.only else []
    for name in kept:
        facts[name] = _facts_from_copy(args.out / name)
        tables[name] = _tables(args.out / name)
    for path in held:
        out = args.out / path.name
        if args.skip_analysis:
            facts[path.name] = _facts_from_copy(out)
        else:
            print(f"analyzing {path}", flush=True)
            facts[path.name] = analyze_run(path, out)
        tables[path.name] = _tables(out)
    found = numbers(tables, facts)
    args.out.mkdir(parents=True, exist_ok=True)
    seed_facts, seeds = seed_runs(args.seeds, args.out, not args.skip_analysis)
    facts.update(seed_facts)
    write_numbers(found, facts, args.out, memory_rows(tables), seeds)
    facts.update(indexed)
    (args.out / "facts.json").write_text(json.dumps(facts, indent=1, default=str))
    if not args.skip_analysis:
        commands = _old_commands(args.out) if kept else {}
        unanalyzed = present - {path.name for path in held} - set(kept)
        commands.update(draw_figures(args.runs, args.out, kept, unanalyzed))
        ordered = [commands[name] for name, _, _ in FIGURES if name in commands]
        (args.out / "commands.txt").write_text("\n".join(ordered) + "\n")
    print((args.out / "numbers.md").read_text())


def _tables(out):
    return {name: read_csv(out / REGISTRY[name].FILE) for name in TABLES} | {
        "observables": read_csv(out / OBSERVABLES_FILE)}


def _kept_runs(analyzed, out):
    """Runs in ``out/facts.json`` with a folder in ``out`` that are not ``analyzed`` now."""
    path = out / "facts.json"
    earlier = json.loads(path.read_text()) if path.is_file() else {}
    names = {run.name for run in analyzed}
    return sorted(name for name in earlier  # "SWEEP/RUN": a --seeds run, not a kept run
                  if "/" not in name and (out / name).is_dir() and name not in names)


def _facts_from_copy(out):
    return json.loads((out.parent / "facts.json").read_text())[out.name]


if __name__ == "__main__":
    main()
