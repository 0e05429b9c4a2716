"""Compress a low-density M0 assembly past jamming and save the minimized state (.npz).

The start states of the benchmarks. Compression runs in LAMMPS (FIRE, then CG), by
affine steps L -> alpha L (alpha = 0.99, refined to 0.998 near the target), each
minimized to |F|_2 < ``--compress-ftol``, until the pressure reaches ``--pressure``
(1e-2 by default); the final state is minimized to |F|_2 < 1e-7 and re-verified with
the numpy double-precision evaluator.

Usage::

    LD_LIBRARY_PATH=/tmp/venv/lib python benchmarks/make_jammed.py --n-rings 64 --monomers 32
    LD_LIBRARY_PATH=/tmp/venv/lib python benchmarks/make_jammed.py --n-rings 3200 \
        --monomers 32 --packing-fraction 0.76 --compress-ftol 1e-5

    LD_LIBRARY_PATH=/tmp/venv/lib python benchmarks/make_jammed.py --n-rings 64 \
        --monomers 32 --tile 7

The committed N = 2048 state was made with the first line (every step to 1e-7).
``--tile k`` instead copies that state k x k times (k^2 64 rings), nudges every
monomer by 1e-3 to break the periodicity and minimizes the copy to 1e-7.
"""

import argparse
import sys
from pathlib import Path

import numpy as np

from openmm_rings import Assembly

sys.path.insert(0, str(Path(__file__).parent))
from lammps_rings import LammpsRings  # noqa: E402

FTOL = 1e-7


def state_path(n_rings, monomers, seed):
    """Where the jammed start state of this size and seed is stored."""
    return Path(__file__).parent / "data" / f"jammed_M0_{n_rings}x{monomers}_seed{seed}.npz"


def compress(assembly, target_pressure, compress_ftol=FTOL, log=print):
    """Quasistatic compression in LAMMPS until the pressure exceeds ``target_pressure``.

    Steps are minimized to ``compress_ftol``; the state returned to ``FTOL``.

    Returns
    -------
    positions : ndarray, shape (N, 3)
    box_length : float
    """
    lmp = LammpsRings(assembly, assembly.positions, assembly.box_length, threads=2)
    previous = (assembly.positions, assembly.box_length)
    alpha = 0.99
    while True:
        lmp.scale_box(alpha)
        stats = _minimize(lmp, compress_ftol)
        ev = assembly.evaluate(lmp.positions, lmp.box_length)
        log(f"L = {lmp.box_length:.6f} rho = {assembly.n_monomers / lmp.box_length**2:.5f}"
            f" P = {ev.pressure:.3e} |F| = {ev.fnorm:.2e} ({stats['iterations']} it)")
        if ev.pressure > 10 * target_pressure and alpha < 0.995:
            lmp.close()
            lmp = LammpsRings(assembly, previous[0], previous[1], threads=2)
            alpha = 0.998
            continue
        if ev.pressure > target_pressure and ev.fnorm < compress_ftol:
            stats = _minimize(lmp, FTOL)
            log(f"final |F| = {stats['fnorm']:.2e} ({stats['iterations']} it)")
            positions, length = lmp.positions, lmp.box_length
            lmp.close()
            return positions, length
        previous = (lmp.positions, lmp.box_length)


def tile(data, copies, seed, log=print):
    """A jammed state copied ``copies`` x ``copies`` times, nudged and re-minimized.

    Returns
    -------
    assembly : Assembly
    positions : ndarray, shape (copies^2 N, 3)
    box_length : float
    """
    length = float(data["box_length"])
    shifts = np.array([(i, j) for i in range(copies) for j in range(copies)]) * length
    xy = (data["positions"][None, :, :2] + shifts[:, None, :]).reshape(-1, 2)
    xy += np.random.default_rng(seed).normal(scale=1e-3, size=xy.shape)
    positions = np.column_stack([xy, np.zeros(len(xy))])
    sizes = np.tile(data["ring_sizes"], copies**2)
    assembly = Assembly.from_arrays(sizes, np.tile(data["ring_K"], copies**2),
                                    copies * length, positions)
    lmp = LammpsRings(assembly, positions, copies * length, threads=2)
    stats = _minimize(lmp, FTOL)
    log(f"tiled {copies}x{copies}: |F| = {stats['fnorm']:.2e} ({stats['iterations']} it)")
    positions = lmp.positions
    lmp.close()
    return assembly, positions, copies * length


def _minimize(lmp, ftol):
    for style in ("fire", "cg", "fire"):
        stats = lmp.minimize(style, ftol, max_iterations=200000)
        if stats["fnorm"] < ftol:
            break
    return stats


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n-rings", type=int, default=64)
    parser.add_argument("--monomers", type=int, default=32)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--pressure", type=float, default=1e-2)
    parser.add_argument("--packing-fraction", type=float, default=None,
                        help="initial disk packing fraction (SPEC default 0.68)")
    parser.add_argument("--compress-ftol", type=float, default=FTOL)
    parser.add_argument("--tile", type=int, default=0,
                        help="copy the saved --n-rings state k x k times instead")
    args = parser.parse_args(argv)
    if args.tile:
        source = np.load(state_path(args.n_rings, args.monomers, args.seed))
        assembly, positions, length = tile(source, args.tile, args.seed)
        n_rings = args.n_rings * args.tile**2
    else:
        assembly = Assembly.generate("M0", n_rings=args.n_rings, mean_monomers=args.monomers,
                                     seed=args.seed, packing_fraction=args.packing_fraction)
        positions, length = compress(assembly, args.pressure, args.compress_ftol)
        n_rings = args.n_rings
    ev = assembly.evaluate(positions, length)
    if not ev.fnorm < FTOL:
        raise RuntimeError(f"final state not minimized: |F| = {ev.fnorm:.3e}")
    out = state_path(n_rings, args.monomers, args.seed)
    out.parent.mkdir(exist_ok=True)
    np.savez_compressed(out, positions=positions, box_length=length,
                        ring_sizes=assembly.ring_sizes, ring_K=assembly.ring_K, seed=args.seed,
                        pressure=ev.pressure, fnorm=ev.fnorm)
    print(f"saved {out}: N = {assembly.n_monomers}, L = {length:.6f}, P = {ev.pressure:.4e},"
          f" |F| = {ev.fnorm:.2e}")


if __name__ == "__main__":
    main()
