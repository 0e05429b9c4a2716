"""Two-dimensional Langevin dynamics, for preparing thermal initial states (SPEC section 2).

OpenMM's Langevin integrators act in 3-D. :func:`langevin_2d_integrator` is the
BAOAB splitting of ``LangevinMiddleIntegrator`` with every velocity update and the
noise multiplied by a per-degree-of-freedom mask (1, 1, 0), so z velocities stay 0
and z coordinates stay exactly 0.

Time is in reduced units tau = sqrt(m sigma^2 / epsilon), which is 1 ps in OpenMM's
units under the mapping sigma -> 1 nm, epsilon -> 1 kJ/mol, m -> 1 amu.
"""

import math
import time
import warnings
from dataclasses import asdict, dataclass, field

import numpy as np
import openmm

from openmm_rings import platform
from openmm_rings.analysis import radius_of_gyration
from openmm_rings.geometry import wrap


def langevin_2d_integrator(temperature, friction, timestep):
    """BAOAB Langevin integrator with motion and noise in x and y only.

    Parameters
    ----------
    temperature : float
        k_B T in reduced units (epsilon).
    friction : float
        Friction coefficient gamma (1 / tau).
    timestep : float
        Time step (tau).

    Returns
    -------
    openmm.CustomIntegrator
        Its per-DOF variable ``mask`` must be set to (1, 1, 0) for every particle
        once a Context exists (:func:`langevin_context` does this).
    """
    integrator = openmm.CustomIntegrator(timestep)
    integrator.addGlobalVariable("a", math.exp(-friction * timestep))
    integrator.addGlobalVariable("b", math.sqrt(1.0 - math.exp(-2.0 * friction * timestep)))
    integrator.addGlobalVariable("kT", temperature)
    integrator.addPerDofVariable("mask", 0.0)
    integrator.addUpdateContextState()
    integrator.addComputePerDof("v", "mask*(v + dt*f/m)")
    integrator.addComputePerDof("x", "x + 0.5*dt*v")
    integrator.addComputePerDof("v", "mask*(a*v + b*sqrt(kT/m)*gaussian)")
    integrator.addComputePerDof("x", "x + 0.5*dt*v")
    return integrator


@dataclass(frozen=True)
class Equilibration:
    """What a preparation run did (written to a run directory's ``equilibration.json``).

    Attributes
    ----------
    positions : ndarray, shape (N, 3)
        Final coordinates wrapped into [0, L), z exactly 0.
    duration : float
        Simulated time (tau).
    steps : int
    center_rms : float
        Root-mean-square displacement of the ring centres over the run, after removing
        the mean drift (reduced length).
    ring_diameter : float
        2 sqrt(<R_g^2>) of the starting rings (a circle's diameter for a circle).
    center_travel : float
        The criterion: run until ``center_rms >= center_travel * ring_diameter`` (0: a
        fixed ``duration``).
    reached : bool
        Whether the criterion was met (True for a fixed duration).
    platform : str
        The platform of the process that finished it.
    wall_s : float
        Wall time (s), summed over the processes whose segments it kept.
    platform_steps : dict of str to int
        Time steps run on each platform, over every process that took part (a resumed
        run may have begun on another platform; the sum is ``steps``).
    """

    positions: np.ndarray
    duration: float
    steps: int
    center_rms: float
    ring_diameter: float
    center_travel: float
    reached: bool
    platform: str
    wall_s: float
    platform_steps: dict

    def record(self):
        """The JSON-ready fields (everything but the positions)."""
        out = asdict(self)
        out.pop("positions")
        return out


SEGMENT_STEPS = 100_000
"""Time steps per segment of a long equilibration: the whole number of intervals nearest
it, at least one (:func:`segment_steps`).

Each segment runs in a Context of its own, its noise seeded from (seed, segment), and a
checkpoint can be taken at its end: a run resumed from one repeats the uninterrupted run
exactly on a deterministic platform (CPU with one thread, Reference). 1e5 steps is
minutes at 10^4 monomers on one core and a second on a GPU, where a new Context costs
about a second."""


@dataclass(frozen=True, eq=False)
class DynamicsCheckpoint:
    """The state of an equilibration at the end of a segment.

    Attributes
    ----------
    positions : ndarray, shape (N, 3)
        Coordinates as integrated (not wrapped), z = 0.
    velocities : ndarray, shape (N, 3)
        Velocities (sigma / tau), z = 0.
    origin : ndarray, shape (N, 3)
        The starting coordinates the travel is measured from (not wrapped).
    steps : int
        Time steps taken (a multiple of ``segment_steps``).
    segment_steps : int
        The segment length the run was cut into (a resume keeps it, so that each
        segment's seed is what it was).
    ring_diameter : float
        The ring diameter the travel is measured in (of the starting state).
    wall_s : float
        Wall time up to this checkpoint (s), summed over the processes that produced it.
    platform : str
        The platform of the segment that ended here.
    travel : float
        The rms displacement of the ring centres from ``origin`` (drift removed) over
        ``ring_diameter`` (NaN where a stored state predates it).
    platform_steps : dict of str to int
        Time steps run on each platform up to here (empty: all ``steps`` on
        ``platform``, as a state stored before this was kept is read).
    """

    positions: np.ndarray
    velocities: np.ndarray
    origin: np.ndarray
    steps: int
    segment_steps: int
    ring_diameter: float
    wall_s: float
    platform: str
    travel: float = float("nan")
    platform_steps: dict = field(default_factory=dict)

    def history(self):
        """``platform_steps``, with a state that predates it credited to ``platform``."""
        return dict(self.platform_steps) or {self.platform: self.steps}

    def arrays(self):
        """The arrays to store (float64)."""
        return {"positions": self.positions, "velocities": self.velocities,
                "origin": self.origin}


def equilibrate(
    assembly,
    positions,
    box_length,
    duration,
    temperature=1.0,
    friction=1.0,
    timestep=0.005,
    seed=0,
    platform_name=None,
    center_travel=0.0,
    max_duration=1e5,
    progress=None,
    resume=None,
    checkpoint=None,
):
    """Run 2-D Langevin dynamics at fixed box, for a time or until the rings have moved.

    Parameters
    ----------
    assembly : openmm_rings.Assembly
    positions : ndarray, shape (N, 3)
        Starting coordinates, z = 0 (with ``resume``, the run's original start).
    box_length : float
    duration : float
        Simulated time (tau); ``round(duration / timestep)`` steps. With
        ``center_travel`` it is the least time and the interval between checks.
    temperature, friction, timestep : float
        k_B T (epsilon), gamma (1 / tau) and dt (tau). The equilibrium states sampled
        do not depend on gamma; the time to decorrelate does (a ring of n monomers
        diffuses with D = k_B T / (n gamma) while free).
    seed : int
        Seeds the initial velocities and the integrator's noise (segment 0 with
        ``seed`` mod 2^31, segment k > 0, and segment 0 when that is 0, with a seed
        drawn from (seed, k); :func:`_segment_seed`).
    platform_name : str, optional
        OpenMM platform. Default: the fastest for dynamics (:func:`dynamics_platform`:
        CUDA, else CPU): dynamics needs no double precision, the quench that follows
        does.
    center_travel : float
        Go on, ``duration`` at a time, until the rms displacement of the ring centres
        reaches this many ring diameters (0: run ``duration`` only).
    max_duration : float
        Upper bound of the simulated time with ``center_travel`` (tau); past it the run
        stops with ``reached = False``.
    progress : callable, optional
        Called as ``progress(time, center_rms / ring_diameter)`` after each interval.
    resume : DynamicsCheckpoint, optional
        Go on from the end of a segment of this same equilibration (same arguments).
    checkpoint : callable, optional
        Called with a :class:`DynamicsCheckpoint` at the end of each segment
        (:func:`segment_steps`) that the run goes on past (a fixed ``duration`` longer
        than a segment is run a segment at a time too).

    Returns
    -------
    Equilibration
    """
    start = time.perf_counter()
    platform_name = platform_name or dynamics_platform()
    chunk = int(round(duration / timestep))
    diameter = ring_diameter(assembly, positions, box_length)
    if chunk == 0:
        final = wrap(np.asarray(positions, dtype=float), box_length)
        return Equilibration(final, 0.0, 0, 0.0, diameter, float(center_travel), True,
                             platform_name, time.perf_counter() - start, {})
    system = assembly.to_openmm(box_length)
    fixed = center_travel == 0  # a fixed duration, itself cut into segments if long
    segment = segment_steps(duration, timestep, center_travel) if resume is None \
        else resume.segment_steps
    interval = min(chunk, segment) if fixed else chunk
    limit = int(round(max_duration / timestep))
    if resume is None:
        current, velocities, steps, spent = positions, initial_velocities(
            assembly, temperature, seed), 0, 0.0
        origin, history = None, {}
    else:
        if resume.steps % resume.segment_steps or (fixed and resume.steps >= chunk):
            raise ValueError(f"a checkpoint at step {resume.steps} is not a segment end of "
                             "this equilibration")
        if resume.platform != platform_name:
            warnings.warn(f"the equilibration stored on {resume.platform} goes on on "
                          f"{platform_name}: not the state an uninterrupted run prepares",
                          stacklevel=2)
        current, velocities, steps, spent = (resume.positions, resume.velocities,
                                             resume.steps, resume.wall_s)
        origin, diameter, history = resume.origin, resume.ring_diameter, resume.history()
    while True:
        context, integrator = langevin_context(
            system, current, velocities, box_length, temperature, friction, timestep,
            _segment_seed(seed, steps // segment), platform_name)
        if origin is None:
            origin = _continuous(context)
        while True:
            taken = min(interval, chunk - steps) if fixed else interval
            integrator.step(taken)
            steps += taken
            history[platform_name] = history.get(platform_name, 0) + taken
            rms = center_rms(assembly, _continuous(context) - origin)
            if progress is not None:
                progress(steps * timestep, rms / diameter)
            done = steps >= chunk if fixed else (rms >= center_travel * diameter
                                                 or steps + chunk > limit)
            if done or steps % segment == 0:
                break
        if done:
            break
        state = context.getState(getPositions=True, getVelocities=True)
        current = np.asarray(state.getPositions(asNumpy=True).value_in_unit(
            openmm.unit.nanometer))
        velocities = np.asarray(state.getVelocities(asNumpy=True).value_in_unit(
            openmm.unit.nanometer / openmm.unit.picosecond))
        if not (np.isfinite(current).all() and np.isfinite(velocities).all()):
            platform.read_evaluation(context)  # raises, naming what broke
        if checkpoint is not None:
            checkpoint(DynamicsCheckpoint(current, velocities, origin, steps, segment,
                                          diameter, spent + time.perf_counter() - start,
                                          platform_name, rms / diameter, dict(history)))
    platform.read_evaluation(context)  # raises on a broken bond or a non-finite state
    final = wrap(_continuous(context), box_length)
    final[:, 2] = 0.0
    return Equilibration(final, steps * timestep, steps, rms, diameter, float(center_travel),
                         bool(rms >= center_travel * diameter), platform_name,
                         spent + time.perf_counter() - start, history)


def langevin_context(system, positions, velocities, box_length, temperature, friction,
                     timestep, seed, platform_name):
    """A Context ready to run 2-D Langevin dynamics (:func:`langevin_2d_integrator`).

    Parameters
    ----------
    system : openmm.System
        From :meth:`openmm_rings.Assembly.to_openmm` at ``box_length``.
    positions, velocities : ndarray, shape (N, 3)
        Coordinates (sigma) and velocities (sigma / tau), z = 0.
    box_length : float
    temperature, friction, timestep : float
        k_B T (epsilon), gamma (1 / tau) and dt (tau).
    seed : int
        The integrator's noise seed, in [1, 2^31) (0 makes OpenMM choose one).
    platform_name : str

    Returns
    -------
    context : openmm.Context
    integrator : openmm.CustomIntegrator
        Its ``mask`` set to (1, 1, 0) for every particle.
    """
    integrator = langevin_2d_integrator(temperature, friction, timestep)
    integrator.setRandomNumberSeed(seed)
    context = platform.create_context(system, integrator, platform_name)
    platform.set_configuration(context, positions, box_length)
    mask = np.zeros((system.getNumParticles(), 3))
    mask[:, :2] = 1.0
    integrator.setPerDofVariableByName("mask", mask)
    context.setVelocities(velocities)
    return context, integrator


def segment_steps(duration, timestep, center_travel):
    """The time steps of one segment of an equilibration (:data:`SEGMENT_STEPS`).

    Parameters
    ----------
    duration, timestep, center_travel : float
        As :func:`equilibrate`'s (tau, tau, ring diameters).

    Returns
    -------
    int
        A whole number of the run's intervals (``duration`` with ``center_travel``, else
        at most ``SEGMENT_STEPS`` steps of the fixed duration), the one nearest
        ``SEGMENT_STEPS``, at least one.
    """
    chunk = int(round(duration / timestep))
    interval = min(chunk, SEGMENT_STEPS) if center_travel == 0 else chunk
    return interval * max(1, round(SEGMENT_STEPS / interval))


def initial_velocities(assembly, temperature, seed):
    """Maxwell-Boltzmann velocities in x and y, no net momentum.

    Parameters
    ----------
    assembly : openmm_rings.Assembly
    temperature : float
        k_B T (epsilon).
    seed : int
        Seeds ``numpy.random.default_rng``.

    Returns
    -------
    ndarray, shape (N, 3)
        sigma / tau; z = 0.
    """
    rng = np.random.default_rng(seed)
    velocities = np.zeros((assembly.n_monomers, 3))
    velocities[:, :2] = rng.normal(
        scale=math.sqrt(temperature / assembly.constants.mass), size=(assembly.n_monomers, 2)
    )
    velocities[:, :2] -= velocities[:, :2].mean(axis=0)
    return velocities


def _segment_seed(seed, segment):
    """The integrator seed of a segment, in [1, 2^31): ``seed`` mod 2^31 for the first
    (as before segments existed), else one drawn from (seed, segment). Never 0, which
    OpenMM reads as 'choose one at random' (a run of seed 0 would not repeat)."""
    if segment == 0 and seed % 2**31:
        return int(seed % 2**31)
    return int(np.random.SeedSequence([int(seed), segment]).generate_state(1)[0] % (2**31 - 1)) + 1


def dynamics_platform(present=None):
    """The platform for Langevin dynamics: CUDA, else CPU, else the first present of
    OpenCL and Reference (mixed or single precision is enough for sampling)."""
    present = platform.available_platforms() if present is None else present
    return next(name for name in ("CUDA", "CPU", "OpenCL", "Reference") if name in present)


def _continuous(context):
    """Positions as integrated (not wrapped: each monomer's path is continuous), (N, 3)."""
    state = context.getState(getPositions=True)
    return np.asarray(state.getPositions(asNumpy=True).value_in_unit(openmm.unit.nanometer))


def center_rms(assembly, displacement):
    """The rms over rings of the centre displacement, the mean drift removed.

    Parameters
    ----------
    assembly : openmm_rings.Assembly
    displacement : ndarray, shape (N, 3)
        Each monomer's displacement along its continuous (unwrapped) path (reduced
        length); z is ignored.

    Returns
    -------
    float
        sqrt(<|c_i - <c>|^2>) over rings i, with c_i the mean displacement of ring i's
        monomers (reduced length): the travel :func:`equilibrate` stops on.
    """
    d = displacement[:, :2] - displacement[:, :2].mean(axis=0)
    ring = assembly.topology.ring_index
    sizes = np.bincount(ring)
    centers = np.column_stack([np.bincount(ring, d[:, k]) for k in range(2)]) / sizes[:, None]
    return float(np.sqrt(np.mean(np.sum(centers**2, axis=1))))


def ring_diameter(assembly, positions, box_length):
    """2 sqrt(<R_g^2>) over the rings of ``positions`` (reduced length).

    Parameters
    ----------
    assembly : openmm_rings.Assembly
    positions : ndarray, shape (N, 3)
    box_length : float
    """
    rg = radius_of_gyration(positions, assembly.topology.ring_index, box_length)
    return float(2.0 * np.sqrt(np.mean(rg**2)))
