"""Synthetic run directories with known answers, written with the package's own writers.

The run walks a density grid L_j = L0 alpha^j by grid index: a compression 0 -> J_T,
then cycles J_T -> J_M -> J_T. Its observables follow piecewise-linear curves whose
kinks lie on grid points, so that the trapezoid rule is exact:

- compression of cycle c: P = k_c (rho - rho[J_JAM - 1]) above rho[J_JAM - 1], else 0,
  with k_c = K (1 + 0.5 * 2^-c); Z = 3.4 + 0.1 (j - J_JAM) from J_JAM on, else 0;
  chi_a peaks at J_BUCKLE;
- decompression: P = k'_c (rho - rho[J_UNJAM]) above rho[J_UNJAM], else 0, meeting the
  compression at rho_t.

So rho_J = rho[J_JAM], Z_J = 3.4, rho_b = rho[J_BUCKLE], rho_unjam = rho[J_UNJAM], the
loop area is the triangle (rho[J_UNJAM] - rho[J_JAM - 1]) P_t / 2, and
dP_min = -k_c (rho[J_UNJAM] - rho[J_JAM - 1]) at rho[J_UNJAM].

Frames are elliptical 10-monomer rings (major axis along x) on a 7 x 8 triangular
lattice whose sites scale affinely with L: every ring has z = 6. Frames are kept
like the runner keeps them: the initial state, every ``every`` steps, the steps at
the frame densities and every turning point.
"""

import textwrap
from types import SimpleNamespace

import numpy as np
import pytest
import yaml

from openmm_rings import io
from openmm_rings.protocol.observe import COLUMNS as OBSERVABLE_COLUMNS

COLUMNS, ROWS, RING = 7, 8, 10
N_RINGS = COLUMNS * ROWS
N_MONOMERS = N_RINGS * RING
L0, ALPHA = 40.0, 0.99
J_T, J_M = 13, 2
J_JAM, J_UNJAM, J_BUCKLE = 5, 7, 10
K = 10.0
BOND = 0.97
ASPECT_UP, ASPECT_DOWN = 1.15, 1.08
RING_K = 30.0


def length(j):
    """Box side of grid point j."""
    return L0 * ALPHA**j


def density(j):
    """Density of grid point j."""
    return N_MONOMERS / length(j) ** 2


def slope(cycle):
    """k_c, the compression slope of P in cycle ``cycle``."""
    return K * (1.0 + 0.5 * 2.0**-cycle)


def top_pressure(cycle):
    """P at rho_t in cycle ``cycle``."""
    return slope(cycle) * (density(J_T) - density(J_JAM - 1))


def pressure(j, cycle, direction):
    """The synthetic P at grid point j."""
    if direction >= 0:
        return slope(cycle) * max(density(j) - density(J_JAM - 1), 0.0) if cycle else 0.0
    back = top_pressure(cycle) / (density(J_T) - density(J_UNJAM))
    return back * max(density(j) - density(J_UNJAM), 0.0)


def lattice_centers(box_length):
    """(N_RINGS, 2) triangular-lattice sites scaled to the box."""
    sites = [
        ((column + 0.5 * (row % 2) + 0.3) / COLUMNS, (row + 0.2) / ROWS)
        for row in range(ROWS)
        for column in range(COLUMNS)
    ]
    return np.asarray(sites) * box_length


def ellipse(center, aspect, angle=0.0):
    """(RING, 2) monomers of an elliptical ring of aspect ``aspect`` rotated by ``angle``."""
    radius = BOND / (2.0 * np.sin(np.pi / RING))
    t = 2.0 * np.pi * np.arange(RING) / RING
    xy = np.column_stack((radius * aspect * np.cos(t), radius / aspect * np.sin(t)))
    rotation = np.array([[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]])
    return np.asarray(center) + xy @ rotation.T


def configuration(box_length, aspect, perturb=None, info=None):
    """(N_MONOMERS, 3) positions; ``perturb(info, centers, angles)`` may edit both."""
    centers = lattice_centers(box_length)
    angles = np.zeros(N_RINGS)
    if perturb is not None:
        perturb(info, centers, angles)
    xy = np.concatenate([ellipse(c, aspect, a) for c, a in zip(centers, angles, strict=True)])
    xy = np.mod(xy, box_length)
    return np.column_stack((xy, np.zeros(len(xy))))


def plan(n_cycles):
    """Legs as (target grid index, direction): a compression then n_cycles - 1 cycles."""
    legs = [(J_T, 1)]
    for _ in range(n_cycles - 1):
        legs += [(J_M, -1), (J_T, 1)]
    return legs


def write_run(
    directory,
    n_cycles=4,
    final_decompression=True,
    every=0,
    frame_indices=(J_T - 2, J_JAM + 1),
    precise=True,
    perturb=None,
    trajectory=True,
):
    """Write a synthetic run directory; returns the directory.

    Parameters
    ----------
    n_cycles : int
        Compressions to rho_t.
    final_decompression : bool
        End with a decompression (so the last cycle is complete).
    every : int
        Keep a frame every this many steps (0: none).
    frame_indices : sequence of int
        Grid points whose frames are kept on every pass (``output.densities``).
    precise : bool
        Store float64 positions in the trajectory.
    perturb : callable, optional
        ``perturb(info, centers, angles)`` edits a frame's ring centres and angles in
        place; ``info`` has ``step, cycle, direction, j, turning``.
    trajectory : bool
        Write ``trajectory.nc`` at all.
    """
    directory.mkdir(parents=True, exist_ok=True)
    legs = plan(n_cycles) + ([(J_M, -1)] if final_decompression else [])
    protocol = {
        "name": "synthetic",
        "system": {"parameter_set": "M0", "n_rings": N_RINGS, "mean_monomers": RING, "seed": 1},
        "initial": {"density": density(0)},
        "step": {"alpha": ALPHA, "remap": "affine", "ftol": 1e-7, "minimizer": {"method": "fire"}},
        "schedule": [{"to": density(target)} for target, _ in legs],
        "output": {
            "every": every,
            "densities": [density(j) for j in frame_indices],
            "turning_points": True,
            "precise_frames": precise,
            "checkpoint_every": 50,
        },
    }
    (directory / "protocol.yaml").write_text(yaml.safe_dump(protocol, sort_keys=False))
    sizes = np.full(N_RINGS, RING)
    io.write_topology(directory / "topology.psf", sizes)
    table = io.ObservablesWriter(directory / "observables.csv", OBSERVABLE_COLUMNS)
    frames = None
    if trajectory:
        frames = io.TrajectoryWriter(directory / "trajectory.nc", N_MONOMERS, precise=precise)
    state = {"step": 0, "cycle": 0, "j": 0}

    def emit(leg, direction, turning):
        j, cycle, step = state["j"], state["cycle"], state["step"]
        rho, box = density(j), length(j)
        jammed = direction >= 0 and cycle > 0 and j >= J_JAM
        row = dict.fromkeys(OBSERVABLE_COLUMNS, 0.0)
        row.update(
            step=step,
            cycle=cycle,
            leg=leg,
            direction=direction,
            rho=rho,
            L=box,
            P=pressure(j, cycle, direction),
            Z=3.4 + 0.1 * (j - J_JAM) if jammed else 0.0,
            mean_a=0.01 + 0.02 * j,
            chi_a=0.2 + np.exp(-0.5 * (j - J_BUCKLE) ** 2),
            fnorm=1e-8,
            converged=True,
            iterations=10,
            force_evaluations=20,
            wall_s=0.01,
        )
        table.append(row)
        keep = step == 0 or turning or j in frame_indices or (every and step % every == 0)
        if frames is not None and keep:
            info = {
                "step": step,
                "cycle": cycle,
                "direction": direction,
                "j": j,
                "turning": turning,
            }
            aspect = ASPECT_DOWN if direction < 0 else ASPECT_UP
            positions = configuration(box, aspect, perturb, info)
            frames.write(
                positions, box, time=step, density=rho, step=step, cycle=cycle, pressure=row["P"]
            )
        return positions if frames is not None and keep else None

    last = emit(0, 0, False)
    for leg, (target, direction) in enumerate(legs):
        if direction == 1:
            state["cycle"] += 1
        while state["j"] != target:
            state["j"] += 1 if direction == 1 else -1
            state["step"] += 1
            positions = emit(leg, direction, state["j"] == target)
            last = positions if positions is not None else last
    table.close()
    if frames is not None:
        frames.close()
    if last is None:
        last = configuration(length(state["j"]), ASPECT_UP)
    io.save_checkpoint(
        directory / "checkpoint.npz",
        {"positions": last, "ring_sizes": sizes, "ring_K": np.full(N_RINGS, RING_K)},
        {"note": "synthetic"},
    )
    (directory / "status.json").write_text('{"status": "done"}')
    return directory


@pytest.fixture(scope="session")
def synthetic():
    """The synthetic-run builder and its constants."""
    return SimpleNamespace(
        write_run=write_run,
        density=density,
        length=length,
        slope=slope,
        top_pressure=top_pressure,
        pressure=pressure,
        lattice_centers=lattice_centers,
        configuration=configuration,
        N_RINGS=N_RINGS,
        N_MONOMERS=N_MONOMERS,
        J_T=J_T,
        J_M=J_M,
        J_JAM=J_JAM,
        J_UNJAM=J_UNJAM,
        J_BUCKLE=J_BUCKLE,
        ASPECT_UP=ASPECT_UP,
        ASPECT_DOWN=ASPECT_DOWN,
        COLUMNS=COLUMNS,
        ROWS=ROWS,
    )


@pytest.fixture(scope="session")
def cyclic_run(tmp_path_factory, synthetic):
    """A 4-cycle synthetic run with frames at two densities and at every turning point."""
    return synthetic.write_run(tmp_path_factory.mktemp("runs") / "cyclic")


EVERY_STEP_PROTOCOL = textwrap.dedent("""\
    name: replayed
    system: {parameter_set: M0, n_rings: 4, mean_monomers: 12, seed: 1}
    initial: {equilibration_time: 1.0, placement: lattice}
    step: {alpha: 0.99, platform: Reference}
    schedule:
      - to: 0.60
    output: {every: 1, turning_points: true}
    """)


@pytest.fixture(scope="session")
def every_step_run(tmp_path_factory):
    """A real run (4 rings, Reference platform) compressed to 0.60 with a frame per step."""
    from openmm_rings.cli import main

    tmp = tmp_path_factory.mktemp("every_step")
    (tmp / "p.yaml").write_text(EVERY_STEP_PROTOCOL)
    assert main(["run", str(tmp / "p.yaml"), "--out", str(tmp / "run")]) == 0
    return tmp / "run"
