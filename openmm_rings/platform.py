"""OpenMM platforms, contexts and reading a state back in reduced units.

Platform choice follows the measured precision (README, "Precision, in short";
``tests/test_system.py``): the CPU platform evaluates WCA forces in single
precision and can neither reach nor verify |F| < 1e-7, so automatic choice takes the
fastest *double-precision* platform present for the system's size: CUDA; else OpenCL
(``Precision=double``) from :data:`OPENCL_FROM` monomers up; else Reference. CPU is
used only when asked for by name. :func:`platform_report` is the line a run prints
first: the platform, why, and, where a faster one is missing, how much slower this
one is and the command that installs the faster one.

Measured with ``benchmarks/bench_platforms.py`` (2-core KVM Xeon, Debian 12, OpenMM
8.6.1, pocl 3.1; 2026-12-15; the machine shared by four developers, 1-min load 2-6, so
every run is noisy; benchmarks/RESULTS.md has each run), FIRE on a warm Minimizer, time
per iteration, Reference over the faster pocl device (``basic`` below 10,000 monomers,
``pthread`` above), median and range over the runs:

=========  ===================  ================================  =================
N          Reference / OpenCL   Reference, lowest-load run        runs
=========  ===================  ================================  =================
512        2.4x (2.2-2.5)       0.20 ms (OpenCL basic 0.08 ms)    3
2,048      3.2x (2.5-7.1)       0.80 ms (OpenCL basic 0.23 ms)    4
10,240     4.4x (2.6-5.2)       4.1 ms (OpenCL pthread 1.6 ms)    3
=========  ===================  ================================  =================

A pair-list rebuild (a ``Context.reinitialize``) costs 0.16-0.39 s on Reference and
0.29-0.75 s on OpenCL, about twice as much, at every size; the quickstart (512 monomers)
rebuilds once per ~1,700 iterations. So per quasistatic step the two are within ~15 %
at 512 (lowest-load run: 1,700 x 0.20 ms + 0.16 s = 0.50 s against 1,700 x 0.08 ms +
0.29 s = 0.43 s) and which is faster flips with the load; OpenCL wins by ~1.6x at
1,000 monomers and ~2.2x at 2,048 (same model; a larger system may rebuild more often per
iteration, which narrows the margin). Below :data:`OPENCL_FROM` the toolkit takes
Reference: as fast, with a cheaper setup (0.2 s against 0.8 s for OpenCL's kernel
compilation at 2,048, benchmarks/RESULTS.md) and no pocl warning. (Both platforms repeat their own
runs bit for bit: two OpenCL quickstarts gave identical tables and frames.)

A stray "1 error generated." (a compiler line) was reported on every OpenCL run of
another machine; here (pocl 3.1-3+deb12u1, OpenMM 8.6.1) no run prints it, with cold or
warm kernel caches, devices ``basic`` and ``pthread``, 48-10,240 monomers, FIRE, CG,
no pair list and Langevin equilibration, so its cause could not be found or removed;
tests/test_platform.py fails, naming the output, wherever it appears.

OpenMM's OpenCL platform prints a warning about pocl to standard output at every
Context creation and reinitialization, i.e. at every Verlet-list rebuild: some forty
lines per quasistatic step, through the progress bar. :func:`openmm_quietly` passes
it through once per process and drops the repeats.
"""

import os
import sys
import tempfile
from contextlib import contextmanager
from dataclasses import dataclass

import numpy as np
import openmm

from openmm_rings.errors import BondBrokenError, ParameterError
from openmm_rings.geometry import minimum_image
from openmm_rings.system import FORCE_GROUPS

DOUBLE_PRECISION_ORDER = ("CUDA", "OpenCL", "Reference")

OPENCL_FROM = 1_000
"""Monomers from which automatic choice prefers OpenCL to Reference (module docstring)."""

REFERENCE_SLOWDOWN = ((512, 2.4), (2_048, 3.2), (10_240, 4.4))
"""(N, Reference time / OpenCL time per FIRE iteration), measured (module docstring)."""

POCL_INSTALL = "apt-get install -y ocl-icd-libopencl1 pocl-opencl-icd"
"""Debian/Ubuntu packages that give a CPU the double-precision OpenCL platform."""

POCL_BASIC_BELOW = 10_000
"""Below this many particles pocl's single-threaded ``basic`` device is faster than its
``pthread`` device (measured: 2x at N = 2048; ``pthread`` 1.7x faster at N = 1e5)."""
_PRECISION_PROPERTY = {"CUDA": "Precision", "OpenCL": "Precision"}
POCL_WARNING = "WARNING: Using an unsupported OpenCL implementation."
"""The line OpenMM's OpenCL platform writes (``std::cout``) for every context on pocl."""
_warned = False


def available_platforms():
    """Names of the OpenMM platforms this installation can load."""
    return [
        openmm.Platform.getPlatform(i).getName() for i in range(openmm.Platform.getNumPlatforms())
    ]


def prefer_pocl_device(n_particles):
    """Choose pocl's CPU device for a system size, unless ``POCL_DEVICES`` is already set.

    pocl reads the variable when the process creates its first OpenCL context, so this
    takes effect only before that; it has no effect on GPU OpenCL drivers.
    """
    if "POCL_DEVICES" not in os.environ and n_particles < POCL_BASIC_BELOW:
        os.environ["POCL_DEVICES"] = "basic"


def select_platform(name=None, n_particles=None):
    """An OpenMM platform and its properties, double precision wherever it has a choice.

    Parameters
    ----------
    name : str, optional
        ``"CUDA"``, ``"OpenCL"``, ``"Reference"`` or ``"CPU"``. ``None`` takes the
        fastest double-precision platform present for the size (:func:`auto_platform`).
    n_particles : int, optional
        System size (monomers): decides between OpenCL and Reference and picks
        pocl's device (:func:`prefer_pocl_device`). ``None``: the first of CUDA,
        OpenCL, Reference that is present.

    Returns
    -------
    platform : openmm.Platform
    properties : dict
        Platform properties to pass to ``openmm.Context`` (``{"Precision": "double"}``
        on CUDA and OpenCL).

    Raises
    ------
    ParameterError
        ``platform``, if the named platform is not available.
    """
    present = available_platforms()
    if name is None:
        name = auto_platform(n_particles, present)
    if name not in present:
        raise ParameterError(
            "platform", f"{name!r} is not available; present: {', '.join(present)}"
        )
    if name == "OpenCL" and n_particles is not None:
        prefer_pocl_device(n_particles)
    properties = {_PRECISION_PROPERTY[name]: "double"} if name in _PRECISION_PROPERTY else {}
    if name == "CPU":
        properties["Threads"] = cpu_threads()
    return openmm.Platform.getPlatformByName(name), properties


def cpu_threads():
    """Threads of a CPU-platform Context: ``OPENMM_CPU_THREADS`` if set, else one.

    OpenMM's CPU platform does not repeat its own trajectories on more than one thread:
    two 1,000-step Langevin runs of the same 2,500 monomers with the same seed, in one
    process, end 6e-5 sigma apart on two threads (``DeterministicForces`` true or not)
    and identical on one (``tests/test_dynamics.py``); two 100-ring preparations of one
    protocol ended 1e-7 apart in their ring-centre travel and quenched 0.46 sigma apart.
    One thread makes a protocol's preparation repeat bit for bit, and keeps a sweep's
    workers (one core each) from oversubscribing the node. ``OPENMM_CPU_THREADS=N``
    gives up the repeat; it speeds up the force evaluations only (the 2-D Langevin
    preparation is no faster on two threads: benchmarks/RESULTS.md).
    """
    return os.environ.get("OPENMM_CPU_THREADS", "1")


def auto_platform(n_particles=None, present=None):
    """The platform automatic choice takes for a system of ``n_particles`` monomers.

    CUDA where present; else OpenCL from :data:`OPENCL_FROM` monomers up (or when the
    size is not given); else Reference.
    """
    present = available_platforms() if present is None else present
    order = list(DOUBLE_PRECISION_ORDER)
    if n_particles is not None and n_particles < OPENCL_FROM:
        order.remove("OpenCL")
    return next(p for p in order if p in present)


def reference_slowdown(n_particles):
    """Reference's time per FIRE iteration over OpenCL's, at the nearest measured size."""
    sizes = np.array([n for n, _ in REFERENCE_SLOWDOWN])
    nearest = int(np.argmin(np.abs(np.log(sizes) - np.log(max(n_particles, 1)))))
    return REFERENCE_SLOWDOWN[nearest]


def install_command():
    """The one command that installs pocl here (``sudo`` unless running as root)."""
    sudo = "" if hasattr(os, "geteuid") and os.geteuid() == 0 else "sudo "
    return f"{sudo}{POCL_INSTALL}"


def platform_report(name, n_particles, present=None):
    """The line a run prints first: the platform it uses, why, and what is missing.

    Parameters
    ----------
    name : str or None
        The platform asked for (``None``: automatic choice).
    n_particles : int
        Monomers.
    present : list of str, optional
        Platforms present (default: :func:`available_platforms`).

    Returns
    -------
    str
        ``platform: NAME (notes; ...)``; for Reference at a size where OpenCL is
        faster and absent, how much slower it is and the command that installs pocl.
    """
    present = available_platforms() if present is None else present
    chosen = name if name is not None else auto_platform(n_particles, present)
    notes = ["as asked" if name is not None else f"chosen for {n_particles} monomers"]
    if chosen == "CPU":
        notes.append("single precision: it can neither reach nor verify |F| < 1e-7")
    else:
        notes.append("double precision")
    if chosen == "OpenCL":
        device = os.environ.get("POCL_DEVICES") or (
            "basic" if n_particles < POCL_BASIC_BELOW else "pthread")
        notes.append(f"pocl device {device} if the OpenCL is pocl")
    if chosen == "Reference":
        if n_particles < OPENCL_FROM and "CUDA" not in present:
            notes.append("as fast as OpenCL on a CPU at this size")
        else:
            size, ratio = reference_slowdown(n_particles)
            faster = next((p for p in ("CUDA", "OpenCL") if p in present), None)
            if faster == "OpenCL":
                notes.append(f"OpenCL, present, is {ratio:g}x faster per FIRE iteration at "
                             f"{size} monomers on 2 CPU cores")
            elif faster:
                notes.append(f"{faster}, present, is faster")
            else:
                notes.append(f"no OpenCL found: about {ratio:g}x slower per FIRE iteration "
                             f"than OpenCL on pocl at {size} monomers (2 CPU cores); to fix, "
                             f"run: {install_command()}")
    return f"platform: {chosen} ({'; '.join(notes)})"


def create_context(system, integrator=None, platform=None):
    """An ``openmm.Context`` on the chosen platform.

    Parameters
    ----------
    system : openmm.System
    integrator : openmm.Integrator, optional
        Defaults to a ``VerletIntegrator`` (only forces and energies are used).
    platform : str, optional
        Platform name, see :func:`select_platform`.
    """
    chosen, properties = select_platform(platform, system.getNumParticles())
    integrator = integrator if integrator is not None else openmm.VerletIntegrator(0.001)
    with openmm_quietly():
        return openmm.Context(system, integrator, chosen, properties)


@contextmanager
def openmm_quietly():
    """Drop repeats of :data:`POCL_WARNING` from what OpenMM writes to standard output.

    OpenMM writes it with ``std::cout``, below Python, so file descriptor 1 is pointed
    at a temporary file for the duration; on exit everything written there goes back
    to standard output, except the warning after its first appearance in the process.
    Where descriptor 1 cannot be redirected, output is left alone.
    """
    global _warned
    sys.stdout.flush()
    try:
        saved = os.dup(1)
    except OSError:
        yield
        return
    with tempfile.TemporaryFile() as captured:
        os.dup2(captured.fileno(), 1)
        try:
            yield
        finally:
            os.dup2(saved, 1)
            os.close(saved)
            captured.seek(0)
            text = captured.read().decode(errors="replace")
            kept = []
            for line in text.splitlines(keepends=True):
                if line.startswith(POCL_WARNING):
                    if _warned:
                        continue
                    _warned = True
                kept.append(line)
            if kept:
                sys.stdout.write("".join(kept))
                sys.stdout.flush()


def set_configuration(context, positions, box_length):
    """Load positions and box into a context.

    Parameters
    ----------
    context : openmm.Context
    positions : ndarray, shape (N, 3)
        Coordinates with z = 0 (reduced units).
    box_length : float
        Side L; the z side is kept as the System built it.
    """
    c = context.getSystem().getDefaultPeriodicBoxVectors()[2]
    context.setPeriodicBoxVectors(openmm.Vec3(box_length, 0, 0), openmm.Vec3(0, box_length, 0), c)
    context.setPositions(np.ascontiguousarray(positions, dtype=float))


@dataclass(frozen=True, eq=False)
class PlatformEvaluation:
    """Energies and forces read back from an OpenMM context (reduced units).

    Attributes
    ----------
    energy, energy_wca, energy_fene, energy_bend : float
        Potential energy and its terms.
    forces : ndarray, shape (N, 3)
    """

    energy: float
    energy_wca: float
    energy_fene: float
    energy_bend: float
    forces: np.ndarray

    @property
    def fnorm(self):
        """2-norm of the global force vector (x and y components)."""
        return float(np.sqrt(np.sum(self.forces[:, :2] ** 2)))


def read_evaluation(context, energy_scale=1.0):
    """Per-term energies and forces of the context's current configuration.

    Parameters
    ----------
    context : openmm.Context
    energy_scale : float
        The factor the System was built with; results are divided by it.

    Raises
    ------
    BondBrokenError
        If the energy is not finite because a FENE bond is at or past R_F.
    FloatingPointError
        If the energy or forces are not finite for another reason.
    """
    terms = {}
    for name, group in FORCE_GROUPS.items():
        state = context.getState(getEnergy=True, groups={group})
        terms[name] = state.getPotentialEnergy().value_in_unit(openmm.unit.kilojoule_per_mole)
    state = context.getState(getForces=True, getPositions=True)
    forces = state.getForces(asNumpy=True).value_in_unit(
        openmm.unit.kilojoule_per_mole / openmm.unit.nanometer
    )
    values = np.array(list(terms.values()))
    if not (np.all(np.isfinite(values)) and np.all(np.isfinite(forces))):
        positions = state.getPositions(asNumpy=True).value_in_unit(openmm.unit.nanometer)
        box = state.getPeriodicBoxVectors(asNumpy=True).value_in_unit(openmm.unit.nanometer)
        _raise_broken_bonds(context.getSystem(), positions, box[0, 0])
        raise FloatingPointError("OpenMM returned a non-finite energy or force")
    scale = 1.0 / energy_scale
    return PlatformEvaluation(
        energy=scale * float(values.sum()),
        energy_wca=scale * terms["wca"],
        energy_fene=scale * terms["fene"],
        energy_bend=scale * terms["bend"],
        forces=scale * np.asarray(forces),
    )


def _raise_broken_bonds(system, positions, box_length):
    fene = system.getForce(
        next(
            k
            for k in range(system.getNumForces())
            if system.getForce(k).getForceGroup() == FORCE_GROUPS["fene"]
        )
    )
    bonds = np.array([fene.getBondParameters(b)[:2] for b in range(fene.getNumBonds())])
    globals_ = {
        fene.getGlobalParameterName(k): fene.getGlobalParameterDefaultValue(k)
        for k in range(fene.getNumGlobalParameters())
    }
    r_max = globals_["RF"] * globals_["sig"]
    d = minimum_image(positions[bonds[:, 0], :2] - positions[bonds[:, 1], :2], box_length)
    r = np.linalg.norm(d, axis=1)
    broken = r >= r_max
    if broken.any():
        raise BondBrokenError(bonds[broken], r[broken], r_max)
