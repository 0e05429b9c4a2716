"""Grid-Voronoi labelling of one run frame with one thread and with all cores.

    python benchmarks/bench_voronoi.py RUN_DIR [--frame F] [--repeat R]

Prints the best wall time of R tessellations per setting and checks that the labels are
identical (the nearest-monomer query is per point, so threads cannot change it).
"""

import argparse
import os
import time

import numpy as np

from openmm_rings.analysis import GridVoronoi
from openmm_rings.results import RunDirectory
from openmm_rings.results.structure import default_grid


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run")
    parser.add_argument("--frame", type=int, default=-1)
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    run = RunDirectory(args.run)
    frame = int(run.frames["frame"][args.frame])
    positions, length = run.positions(frame), run.box_length(frame)
    grid = default_grid(run.observables["L"].max())
    print(f"{run.name}, frame {frame}: {len(positions)} monomers, L = {length:.2f}, G = {grid}, "
          f"{os.cpu_count()} cores")
    labels = {}
    for workers in (1, -1):
        voronoi = GridVoronoi(grid=grid, workers=workers)
        times = []
        for _ in range(args.repeat):
            start = time.perf_counter()
            voronoi.compute(positions, run.ring_index, length)
            times.append(time.perf_counter() - start)
        labels[workers] = voronoi.labels.copy()
        print(f"workers = {workers:>2}: best {min(times):.3f} s of {args.repeat}")
    print("labels identical:", np.array_equal(labels[1], labels[-1]))


if __name__ == "__main__":
    main()
