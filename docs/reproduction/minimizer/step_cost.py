"""Step by step: what a minimizer costs on the same boxes as the default step, and where it lands.

Issue 18, item 6. Two runs of the same first compression from the same start (the
FIRE-alone run of ``protocols/100rings/sweep_minimizer_fire.yaml`` and the default step
it was forked beside) visit the same densities step by step. For each step both ran
this writes one row: the density, each run's iterations (FIRE) or Newton solves
(second-order step), its minimizer wall time, whether it converged, its Z and P, the
energy difference per monomer, FIRE iterations per Newton solve (a ratio that no
machine load enters) and the wall-time ratio. Below jamming both states sit
at the force tolerance and differ only in which marginal contacts touch (Z), so the
table shows how the cost of FIRE alone grows toward jamming, not a difference in the
packing. A step whose density differs between the two runs is an error (the runs would
not be on the same boxes), except on the last step of either run if it is at the lower
density there (a protocol caps its last step at its end density): that step is left
out, and the output says so::

    L=docs/reproduction/live
    python docs/reproduction/minimizer/step_cost.py \\
        --pair M0 $L/fire_100/system-M0 $L/xc100/default_M0_seed1 \\
        --pair K30 $L/fire_100/system-K30 $L/seeds_100/seed-1_system-K30 \\
        --pair P30 $L/fire_100/system-P30 $L/seeds_100/seed-1_system-P30 \\
        --out docs/reproduction/minimizer/step_cost.csv \\
        --figure docs/reproduction/minimizer/step_cost.png

Wall times are as each run recorded them, on whatever else shared its machine then;
the iteration and solve counts do not depend on that. The figure shows the counts; the
CSV has the wall times, and FIRE's milliseconds per iteration as a measure of the load.
"""

import argparse
import csv
from pathlib import Path

from openmm_rings.io import atomic_write_csv


def read_steps(path):
    """``{step: row}`` of the first compression (leg 0, steps >= 1) of a run directory."""
    with open(Path(path) / "observables.csv") as handle:
        return {int(r["step"]): r for r in csv.DictReader(handle)
                if r["leg"] == "0" and int(r["step"]) >= 1}


def step_rows(system, fire, default):
    """Rows of the steps both runs have, in step order.

    Parameters
    ----------
    system : str
        Label of the pair.
    fire, default : dict
        ``{step: observables row}`` (as :func:`read_steps`) of the two runs; their ``E``
        is the energy per monomer (``openmm_rings.protocol.observe``).

    Returns
    -------
    rows : list of dict
        One row per step on the same box in both runs.
    capped : list of int
        Steps left out because they are the last step of one run and at a lower density
        there than in the other (capped at its protocol's end density).

    Raises
    ------
    ValueError
        If a step's density differs between the runs (relative 1e-9), other than a
        capped last step.
    """
    rows, capped = [], []
    for step in sorted(set(fire) & set(default)):
        a, b = fire[step], default[step]
        rho_a, rho_b = float(a["rho"]), float(b["rho"])
        if abs(rho_a - rho_b) > 1e-9 * rho_b:
            if (step == max(fire) and rho_a < rho_b) or (step == max(default) and rho_b < rho_a):
                capped.append(step)
                continue
            raise ValueError(f"{system}: step {step} is at rho {rho_a} in one run and "
                             f"{rho_b} in the other: not the same boxes")
        wall_a, wall_b = float(a["wall_s"]), float(b["wall_s"])
        rows.append({
            "system": system, "step": step, "rho": rho_b,
            "fire_iterations": int(a["iterations"]), "fire_wall_s": wall_a,
            "fire_ms_per_iteration": 1e3 * wall_a / max(int(a["iterations"]), 1),
            "fire_converged": a["converged"] == "True", "fire_Z": float(a["Z"]),
            "fire_P": float(a["P"]),
            "default_solves": int(b["newton_solves"]), "default_wall_s": wall_b,
            "default_converged": b["converged"] == "True", "default_Z": float(b["Z"]),
            "default_P": float(b["P"]),
            "dE_per_monomer": float(a["E"]) - float(b["E"]),
            "iterations_per_solve": int(a["iterations"]) / max(int(b["newton_solves"]), 1),
            "wall_ratio": wall_a / wall_b if wall_b > 0 else float("nan"),
        })
    return rows, capped


def draw(rows, path):
    """Iterations and solves per step, and their ratio, against rho, per system."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (top, bottom) = plt.subplots(2, 1, figsize=(6, 6), sharex=True)
    for k, system in enumerate(dict.fromkeys(r["system"] for r in rows)):
        mine = [r for r in rows if r["system"] == system]
        rho = [r["rho"] for r in mine]
        color = f"C{k}"
        top.semilogy(rho, [r["fire_iterations"] for r in mine], "o-", color=color, ms=3,
                     label=f"{system}: FIRE iterations")
        top.semilogy(rho, [r["default_solves"] for r in mine], "s--", color=color, ms=3,
                     mfc="none", label=f"{system}: default-step Newton solves")
        bottom.semilogy(rho, [r["iterations_per_solve"] for r in mine], "o-", color=color,
                        ms=3, label=system)
        missed = [r for r in mine if not r["fire_converged"]]
        top.semilogy([r["rho"] for r in missed], [r["fire_iterations"] for r in missed], "x",
                     color="k", ms=8)
    top.set_ylabel("per step")
    top.legend(fontsize=7)
    bottom.set_ylabel("FIRE iterations per Newton solve")
    bottom.set_xlabel(r"$\rho$")
    bottom.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--pair", nargs=3, action="append", required=True,
                   metavar=("SYSTEM", "FIRE_RUN", "DEFAULT_RUN"),
                   help="a label and the two run directories (repeat per system)")
    p.add_argument("--out", type=Path, required=True, help="CSV to write")
    p.add_argument("--figure", type=Path, help="PNG to write")
    args = p.parse_args(argv)
    rows, notes = [], []
    for system, fire, default in args.pair:
        try:
            mine, capped = step_rows(system, read_steps(fire), read_steps(default))
        except ValueError as error:
            p.error(str(error))
        rows += mine
        notes += [f"{system}: step {step} left out, the last of one run and on another "
                  "box in the other (a protocol's end density)" for step in capped]
    if not rows:
        p.error("--pair: the runs share no step")
    args.out.parent.mkdir(parents=True, exist_ok=True)
    atomic_write_csv(args.out, rows)
    if args.figure:
        draw(rows, args.figure)
    for system in dict.fromkeys(r["system"] for r in rows):
        mine = [r for r in rows if r["system"] == system]
        fire = sum(r["fire_wall_s"] for r in mine)
        default = sum(r["default_wall_s"] for r in mine)
        same_z = sum(r["fire_Z"] == r["default_Z"] for r in mine)
        print(f"{system}: steps {mine[0]['step']}-{mine[-1]['step']}, "
              f"{sum(r['fire_iterations'] for r in mine)} FIRE iterations "
              f"({sum(not r['fire_converged'] for r in mine)} unconverged) in {fire:.0f} s "
              f"against {sum(r['default_solves'] for r in mine)} solves in {default:.0f} s "
              f"({fire / default:.0f}x); same Z on {same_z} of {len(mine)} steps")
    for note in notes:
        print(note)


if __name__ == "__main__":
    main()
