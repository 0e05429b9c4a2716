"""One jammed quasistatic step minimized by the toolkit and by LAMMPS: the same minimum.

A real run (8 K30 rings of 16 monomers, Reference platform, the default minimizer)
is compressed well past jamming (P ~ 12) and then takes one ordinary small step
(alpha = 0.99948, clipped onto the last target). LAMMPS starts from the run's float64
frame before that step, applies ``change_box ... remap`` to the same box and minimizes
with ``cg`` (the paper's minimizer). LAMMPS is driven here directly, from its own data
file (SPEC section 1: ``lj/cut`` at 2^(1/6) shifted, ``fene`` K = 30, R0 = 1.5 with its
LJ part off, ``special_bonds lj 1 1 1``, ``angle_style cosine``), sharing nothing with
the toolkit but the start coordinates.

Tolerance: two states with |F| < f_tol near one minimum differ by at most
|dx| <= (|F_a| + |F_b|) / lambda_min, lambda_min the lowest non-zero eigenvalue of the
Hessian there (measured here by finite differences of LAMMPS forces; the two global
translations are removed first, and the test asserts there is no other zero mode).
The pressures then differ by at most |grad P| |dx|, with |grad P| measured the same way.

LAMMPS comes from PyPI (``pip install lammps mpich``); its MPI library lives in the
environment's ``lib`` folder, which is preloaded here so no ``LD_LIBRARY_PATH`` is needed.
"""

import textwrap
from pathlib import Path

import netCDF4
import numpy as np
import pytest

from openmm_rings.cli import main

PROTOCOL = textwrap.dedent("""\
    name: lammps-step
    system: {parameter_set: K30, n_rings: 8, mean_monomers: 16, seed: 3}
    initial: {equilibration_time: 1.0, placement: lattice}
    step: {alpha: 0.985, platform: Reference}
    schedule:
      - to: 0.58
      - to: 0.5806
    output: {every: 1, turning_points: true}
    """)
FTOL = 1e-7


class Lammps:
    """The ring model in LAMMPS, one configuration at a time."""

    def __init__(self, module, directory, xy, box, sizes, ring_k):
        n = len(xy)
        start = np.concatenate(([0], np.cumsum(sizes)[:-1]))
        bonds = [
            (s + i, s + (i + 1) % m) for s, m in zip(start, sizes, strict=True) for i in range(m)
        ]
        angles = [
            (t + 1, s + i, s + (i + 1) % m, s + (i + 2) % m)
            for t, (s, m) in enumerate(zip(start, sizes, strict=True))
            for i in range(m)
        ]
        lines = [
            "rings", "", f"{n} atoms", f"{len(bonds)} bonds", f"{len(angles)} angles",
            "1 atom types", "1 bond types", f"{len(sizes)} angle types", "",
            f"0 {box:.17g} xlo xhi", f"0 {box:.17g} ylo yhi", "-0.5 0.5 zlo zhi", "",
            "Masses", "", "1 1.0", "", "Atoms # angle", "",
        ]  # fmt: skip
        ring = np.repeat(np.arange(len(sizes)), sizes)
        lines += [f"{i + 1} {ring[i] + 1} 1 {x:.17g} {y:.17g} 0" for i, (x, y) in enumerate(xy)]
        lines += ["", "Bonds", ""] + [
            f"{k + 1} 1 {i + 1} {j + 1}" for k, (i, j) in enumerate(bonds)
        ]
        lines += ["", "Angles", ""]
        lines += [f"{k + 1} {t} {a + 1} {b + 1} {c + 1}" for k, (t, a, b, c) in enumerate(angles)]
        data = Path(directory) / "rings.data"
        data.write_text("\n".join(lines) + "\n")
        self.lmp = module.lammps(cmdargs=["-screen", "none", "-log", "none", "-nocite"])
        self.n, self.box = n, box
        self.lmp.commands_string(f"""
            units lj
            dimension 2
            atom_style angle
            boundary p p p
            atom_modify map array
            read_data {data}
            pair_style lj/cut {2.0 ** (1.0 / 6.0):.17g}
            pair_modify shift yes
            pair_coeff * * 1.0 1.0
            bond_style fene
            bond_coeff 1 30.0 1.5 0.0 0.0
            special_bonds lj 1 1 1
            angle_style cosine
            neighbor 0.3 bin
            neigh_modify delay 0 every 1 check yes
            fix 2d all enforce2d
            compute virial all pressure NULL virial
            thermo_style custom step pe c_virial fnorm
            thermo_modify norm no
        """)
        for t, k in enumerate(ring_k, start=1):
            self.lmp.command(f"angle_coeff {t} {k:.17g}")

    def change_box(self, box):
        self.lmp.command(
            f"change_box all x final 0 {box:.17g} y final 0 {box:.17g} remap units box"
        )
        self.box = box

    def minimize(self, ftol):
        self.lmp.commands_string("min_style cg\nmin_modify line quadratic")
        self.lmp.command(f"minimize 0 {ftol:.17g} 200000 2000000")
        self.lmp.command("run 0")

    def _sorted(self, name):
        values = np.array(self.lmp.numpy.extract_atom(name)[: self.n, :2], dtype=float)
        ids = np.array(self.lmp.numpy.extract_atom("id")[: self.n], dtype=np.int64)
        out = np.empty_like(values)
        out[ids - 1] = values
        return out

    @property
    def positions(self):
        return self._sorted("x")

    @property
    def forces(self):
        return self._sorted("f")

    @property
    def pressure(self):
        from lammps import LMP_STYLE_GLOBAL, LMP_TYPE_SCALAR

        return float(self.lmp.extract_compute("virial", LMP_STYLE_GLOBAL, LMP_TYPE_SCALAR))

    def evaluate(self, xy):
        """(forces (N, 2), pressure) at coordinates ``xy`` (ordered by atom id)."""
        x = self.lmp.numpy.extract_atom("x")
        ids = np.array(self.lmp.numpy.extract_atom("id")[: self.n], dtype=np.int64)
        x[: self.n, :2] = np.mod(xy[ids - 1], self.box)
        self.lmp.command("run 0")
        return self.forces, self.pressure

    def close(self):
        self.lmp.close()


@pytest.fixture(scope="module")
def step(tmp_path_factory, lammps_module):
    module = lammps_module
    tmp = tmp_path_factory.mktemp("lammps_step")
    (tmp / "p.yaml").write_text(PROTOCOL)
    assert main(["run", str(tmp / "p.yaml"), "--out", str(tmp / "run")]) == 0
    run = tmp / "run"
    with netCDF4.Dataset(run / "trajectory.nc") as ds:
        xy = np.array(ds["positions"][-2:], dtype=np.float64)[:, :, :2]
        boxes = np.array(ds["box_length"][-2:], dtype=np.float64)
        pressure = np.array(ds["pressure"][-2:], dtype=np.float64)
    with np.load(run / "checkpoint.npz") as checkpoint:
        sizes, ring_k = checkpoint["ring_sizes"], checkpoint["ring_K"]
    lmp = Lammps(module, tmp, xy[0], boxes[0], sizes, ring_k)
    lmp.change_box(boxes[1])
    lmp.minimize(1e-9)
    yield {
        "lmp": lmp,
        "ours": xy[1],
        "box": boxes[1],
        "P_ours": pressure[1],
        "P_before": pressure[0],
        "alpha": boxes[1] / boxes[0],
    }
    lmp.close()


def test_the_step_is_small_and_jammed(step):
    assert 0.999 < step["alpha"] < 1.0
    assert step["P_before"] > 5.0 and step["P_ours"] > step["P_before"]


def test_same_minimum_as_lammps(step):
    lmp, box = step["lmp"], step["box"]
    theirs = lmp.positions
    f_theirs = np.linalg.norm(lmp.forces)
    p_theirs = lmp.pressure
    f_ours, p_check = lmp.evaluate(step["ours"])
    f_ours = np.linalg.norm(f_ours)
    # LAMMPS's own model agrees that the toolkit's state is a minimum to f_tol.
    assert f_theirs < FTOL and f_ours < FTOL
    # tolerance: the same virial of the same coordinates in two codes, to round-off
    assert p_check == pytest.approx(step["P_ours"], rel=1e-9)
    # Hessian of the LAMMPS model at its minimum, by central differences of forces.
    h = 1e-6
    dof = theirs.size
    hessian = np.empty((dof, dof))
    grad_p = np.empty(dof)
    for k in range(dof):
        up, down = theirs.copy().ravel(), theirs.copy().ravel()
        up[k] += h
        down[k] -= h
        f_up, p_up = lmp.evaluate(up.reshape(-1, 2))
        f_down, p_down = lmp.evaluate(down.reshape(-1, 2))
        hessian[:, k] = -(f_up - f_down).ravel() / (2 * h)
        grad_p[k] = (p_up - p_down) / (2 * h)
    hessian = 0.5 * (hessian + hessian.T)
    eigenvalues = np.linalg.eigvalsh(hessian)
    scale = eigenvalues[-1]
    assert np.all(eigenvalues > -1e-6 * scale), "LAMMPS stopped at a saddle"
    zero = np.abs(eigenvalues) < 1e-6 * scale
    assert zero.sum() == 2, "only the two translations may be zero modes"
    lambda_min = eigenvalues[~zero].min()
    d = step["ours"] - theirs
    d -= box * np.round(d / box)
    d -= d.mean(axis=0)  # the translation modes
    bound = (f_ours + f_theirs) / lambda_min
    assert np.linalg.norm(d) <= bound
    assert abs(step["P_ours"] - p_theirs) <= np.linalg.norm(grad_p) * bound + 1e-12
    # And both are far closer than the step moved the monomers (the test can tell).
    assert bound < 1e-3 * np.linalg.norm((1 - step["alpha"]) * box)
