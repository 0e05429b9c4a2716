"""Shared fixtures: tiny assemblies and the LAMMPS reference vectors."""

import contextlib
import ctypes
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

from openmm_rings import Assembly

LAMMPS_DIR = Path(__file__).parent / "data" / "lammps"
LAMMPS_CASES = sorted(p.stem for p in LAMMPS_DIR.glob("*.npz"))


def load_lammps_case(name):
    """One LAMMPS reference configuration as (assembly, dict of arrays)."""
    data = dict(np.load(LAMMPS_DIR / f"{name}.npz"))
    assembly = Assembly.from_arrays(
        data["ring_sizes"], data["ring_K"], float(data["box_length"]), positions=data["positions"]
    )
    return assembly, data


@pytest.fixture(scope="session")
def lammps_module():
    """The lammps module, with libmpi preloaded from this environment (or skip).

    LAMMPS comes from PyPI (``pip install lammps mpich``, in the test extra); its MPI
    library lives in the environment's ``lib`` folder, preloaded here so that no
    ``LD_LIBRARY_PATH`` is needed.
    """
    for name in ("libmpi.so.12", "libmpi.so"):
        candidate = Path(sys.prefix) / "lib" / name
        if candidate.exists():
            ctypes.CDLL(str(candidate), mode=ctypes.RTLD_GLOBAL)
            break
    module = pytest.importorskip("lammps")
    try:
        module.lammps(cmdargs=["-screen", "none", "-log", "none", "-nocite"]).close()
    except OSError as err:  # pragma: no cover - a broken install
        pytest.skip(f"lammps does not load: {err}")
    return module


@pytest.fixture(params=LAMMPS_CASES)
def lammps_case(request):
    """Each LAMMPS reference configuration in turn."""
    return load_lammps_case(request.param)


@pytest.fixture
def overlapping_assembly():
    """Nine 16-monomer rings squeezed so that rings overlap and bonds are strained.

    Returns the assembly and a perturbed configuration in a box 0.85 x its own,
    with monomers pushed across the periodic boundary.
    """
    assembly = Assembly.generate("K30", n_rings=9, mean_monomers=16, packing_fraction=0.75, seed=7)
    rng = np.random.default_rng(11)
    length = 0.85 * assembly.box_length
    positions = assembly.positions * [0.85, 0.85, 0.0]
    positions[:, :2] += rng.normal(scale=0.05, size=(assembly.n_monomers, 2))
    positions[:, :2] += 0.5 * length
    return assembly, positions, length


@pytest.fixture
def stop_equilibration_at():
    """A context manager factory: within ``stop_equilibration_at(tau)``, a run's
    preparation stops as on SIGTERM right after its progress line at ``tau``; the
    context yields the travel (ring diameters) shown at each whole tau until then."""
    from openmm_rings.protocol.run_files import RunFiles

    shown = RunFiles._equilibration_progress

    @contextlib.contextmanager
    def stopping(tau):
        moved = {}

        def stop(duration, travel):
            shown(duration, travel)
            moved[round(duration)] = travel
            if duration == pytest.approx(tau):
                raise KeyboardInterrupt("SIGTERM")

        with pytest.MonkeyPatch.context() as patch:
            patch.setattr(RunFiles, "_equilibration_progress", staticmethod(stop))
            yield moved

    return stopping


TINY_SWEEP_BASE = textwrap.dedent("""\
    name: tiny
    system: {parameter_set: M0, n_rings: 4, mean_monomers: 12}
    initial: {equilibration_time: 0.5}
    step: {alpha: 0.99, platform: Reference}
    schedule:
      - to: 0.6
      - repeat: 2
        legs: [{to: 0.5}, {to: 0.6}]
    output: {every: 0, checkpoint_every: 3}
    """)


@pytest.fixture
def tiny_sweep_base():
    """A sweep's base protocol without a seed (the axes give it): 4 rings, a compression
    and two cycles on the Reference platform."""
    return TINY_SWEEP_BASE
