"""OpenMM platforms, contexts and reading a state back in reduced units.

Platform choice follows the measured precision (README, "Precision, in short";
``tests/test_system.py``): the CPU platform evaluates WCA forces in single
precision and can neither reach nor verify |F| < 1e-7, so automatic choice takes the
fastest *double-precision* platform present: CUDA, then OpenCL (``Precision=double``),
then Reference. CPU is used only when asked for by name.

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
        first of CUDA, OpenCL, Reference that is present.
    n_particles : int, optional
        System size, used to pick pocl's device (:func:`prefer_pocl_device`).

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
        name = next(p for p in DOUBLE_PRECISION_ORDER if p in present)
    if name not in present:
        raise ParameterError(
            "platform", f"{name!r} is not available; present: {', '.join(present)}"
        )
    if name == "OpenCL" and n_particles is not None:
        prefer_pocl_device(n_particles)
    properties = {_PRECISION_PROPERTY[name]: "double"} if name in _PRECISION_PROPERTY else {}
    return openmm.Platform.getPlatformByName(name), properties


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
