"""The ring model in LAMMPS, for side-by-side timings (benchmark helper, not a runtime part).

LAMMPS comes from the ``benchmark`` extra (``pip install lammps mpich``); its shared
libraries need the environment's ``lib`` folder on ``LD_LIBRARY_PATH``.

Model equivalents (SPEC section 1): ``pair_style lj/cut`` at 2^(1/6) shifted,
``bond_style fene`` with K = 30, R0 = 1.5 and its own LJ term off,
``special_bonds lj 1 1 1`` (no exclusions), ``angle_style cosine`` with one angle type
per distinct K, ``dimension 2`` in a thin periodic z box with ``fix enforce2d``.
"""

import os
import re
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from openmm_rings.geometry import wrap
from openmm_rings.model import WCA_CUTOFF_FACTOR

_STATS = re.compile(r"Iterations, force evaluations\s*=\s*(\d+)\s+(\d+)")
_STOP = re.compile(r"Stopping criterion\s*=\s*(.+)")


def ensure_library_path():
    """Re-run this script with the venv's lib on LD_LIBRARY_PATH (LAMMPS's MPI library
    lives there); returns at once when it is already on the path."""
    lib = str(Path(sys.prefix) / "lib")
    if lib in os.environ.get("LD_LIBRARY_PATH", "").split(":"):
        return
    env = dict(os.environ, LD_LIBRARY_PATH=":".join(
        p for p in (lib, os.environ.get("LD_LIBRARY_PATH")) if p))
    os.execve(sys.executable, [sys.executable, *sys.argv], env)


class LammpsRings:
    """A LAMMPS instance holding one configuration of an assembly.

    Parameters
    ----------
    assembly : openmm_rings.Assembly
        Rings and model constants.
    positions : ndarray, shape (N, 3)
        Monomer coordinates (reduced units), z = 0.
    box_length : float
        Side L of the periodic square box.
    threads : int
        1 runs plain serial styles; more runs the OPENMP package's styles
        (``-sf omp -pk omp threads``).
    """

    def __init__(self, assembly, positions, box_length, threads=1):
        from lammps import lammps

        self._dir = tempfile.TemporaryDirectory(prefix="lammps_rings_")
        self._log = Path(self._dir.name) / "log.lammps"
        args = ["-screen", "none", "-log", str(self._log), "-nocite"]
        if threads > 1:
            args += ["-sf", "omp", "-pk", "omp", str(threads)]
        self.lmp = lammps(cmdargs=args)
        self.n = assembly.n_monomers
        self.box_length = float(box_length)
        data = Path(self._dir.name) / "rings.data"
        _write_data(data, assembly, positions, box_length)
        c = assembly.constants
        self.lmp.commands_string(f"""
            units lj
            dimension 2
            atom_style angle
            boundary p p p
            read_data {data}
            pair_style lj/cut {WCA_CUTOFF_FACTOR * c.sigma:.16g}
            pair_modify shift yes
            pair_coeff * * {c.epsilon:.16g} {c.sigma:.16g}
            bond_style fene
            bond_coeff 1 {2.0 * c.fene_k * c.epsilon:.16g} {c.bond_r_max:.16g} 0 0
            special_bonds lj 1 1 1
            angle_style cosine
            neighbor 0.3 bin
            neigh_modify delay 0 every 1 check yes
            fix 2d all enforce2d
            thermo_style custom step pe press fnorm
            thermo_modify norm no
        """)
        for t, k in enumerate(_angle_types(assembly)[1], start=1):
            self.lmp.command(f"angle_coeff {t} {k:.16g}")

    def scale_box(self, alpha):
        """Change L to alpha L, remapping every coordinate affinely (x -> alpha x)."""
        self.box_length *= alpha
        self.lmp.command(
            f"change_box all x final 0 {self.box_length:.17g} y final 0 {self.box_length:.17g}"
            " remap units box"
        )

    def minimize(self, style="cg", ftol=1e-7, timestep=0.002, max_iterations=100000):
        """Minimize to the 2-norm force tolerance ``ftol`` (``minimize 0 ftol ...``).

        Parameters
        ----------
        style : str
            ``"cg"`` (``min_modify line quadratic``) or ``"fire"``.
        ftol : float
            Tolerance on the global force 2-norm.
        timestep : float
            FIRE's initial timestep (its maximum is 10 times this, LAMMPS's default).
        max_iterations : int

        Returns
        -------
        dict
            ``iterations``, ``force_evaluations``, ``wall_time`` (s), ``fnorm``
            (LAMMPS's own final value) and ``stop`` (its stopping criterion).
        """
        if style == "cg":
            self.lmp.commands_string("min_style cg\nmin_modify line quadratic")
        elif style == "fire":
            self.lmp.commands_string(f"min_style fire\ntimestep {timestep:.16g}")
        else:
            raise ValueError(f"unknown LAMMPS min_style {style!r}")
        self.lmp.command("velocity all set 0 0 0")
        start = len(self._log.read_text()) if self._log.exists() else 0
        t0 = time.perf_counter()
        self.lmp.command(f"minimize 0 {ftol:.16g} {max_iterations} {10 * max_iterations}")
        wall = time.perf_counter() - t0
        self.lmp.command("run 0")
        log = self._log.read_text()[start:]
        match = _STATS.findall(log)[-1]
        return {
            "iterations": int(match[0]),
            "force_evaluations": int(match[1]),
            "wall_time": wall,
            "fnorm": float(self.lmp.get_thermo("fnorm")),
            "stop": _STOP.findall(log)[-1].strip(),
        }

    @property
    def positions(self):
        """Current coordinates ordered by monomer, wrapped into [0, L), shape (N, 3)."""
        x = np.array(self.lmp.numpy.extract_atom("x")[: self.n], dtype=float)
        ids = np.array(self.lmp.numpy.extract_atom("id")[: self.n], dtype=np.int64)
        ordered = np.empty_like(x)
        ordered[ids - 1] = x
        ordered[:, :2] = wrap(ordered[:, :2], self.box_length)
        ordered[:, 2] = 0.0
        return ordered

    def close(self):
        """Release the LAMMPS instance and its temporary files."""
        self.lmp.close()
        self._dir.cleanup()


def _angle_types(assembly):
    values, types = np.unique(assembly.topology.angle_K, return_inverse=True)
    return types + 1, values


def _write_data(path, assembly, positions, box_length):
    top = assembly.topology
    angle_type, angle_K = _angle_types(assembly)
    xy = wrap(np.asarray(positions, dtype=float)[:, :2], box_length)
    lines = [
        "ring assembly (openmm_rings benchmark)",
        "",
        f"{top.n_monomers} atoms",
        f"{len(top.bonds)} bonds",
        f"{len(top.angles)} angles",
        "1 atom types",
        "1 bond types",
        f"{len(angle_K)} angle types",
        "",
        f"0 {box_length:.17g} xlo xhi",
        f"0 {box_length:.17g} ylo yhi",
        "-0.5 0.5 zlo zhi",
        "",
        "Masses",
        "",
        f"1 {assembly.constants.mass:.16g}",
        "",
        "Atoms # angle",
        "",
    ]
    lines += [
        f"{i + 1} {r + 1} 1 {x:.17g} {y:.17g} 0" for i, (r, (x, y)) in
        enumerate(zip(top.ring_index.tolist(), xy.tolist(), strict=True))
    ]
    lines += ["", "Bonds", ""]
    lines += [f"{b + 1} 1 {i + 1} {j + 1}" for b, (i, j) in enumerate(top.bonds.tolist())]
    lines += ["", "Angles", ""]
    typed = zip(angle_type.tolist(), top.angles.tolist(), strict=True)
    lines += [f"{a + 1} {t} {i + 1} {j + 1} {k + 1}" for a, (t, (i, j, k)) in enumerate(typed)]
    path.write_text("\n".join(lines) + "\n")
