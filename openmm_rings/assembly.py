"""An assembly of ring polymers: the fixed physics plus a generated starting state.

The :class:`Assembly` holds what does not change along a protocol (rings, their
sizes and stiffnesses, the model constants) and the state it was generated in
(``positions``, ``box_length``). Every evaluation takes the state explicitly, so
one assembly serves any number of configurations.
"""

import numpy as np

from openmm_rings import hessian, platform, reference
from openmm_rings.errors import ParameterError
from openmm_rings.geometry import circumradius, place_disks, regular_polygon, wrap
from openmm_rings.model import ModelConstants
from openmm_rings.population import MIN_RING_SIZE, RingPopulation
from openmm_rings.system import build_system
from openmm_rings.topology import RingTopology

DEFAULT_PACKING_FRACTION = 0.68
"""Default disk packing fraction phi_0 = sum pi (R + 1/2)^2 / L^2 (SPEC section 2)."""


class Assembly:
    """Rings of the model in a periodic square box.

    Build one with :meth:`generate` (sampled population placed at low density) or
    :meth:`from_arrays` (explicit rings, optionally explicit positions).

    Parameters
    ----------
    ring_sizes : array-like of int, shape (n_rings,)
        Monomers per ring (each >= 6).
    ring_K : array-like of float, shape (n_rings,)
        Bending stiffness per ring (> 0).
    positions : ndarray, shape (N, 3)
        Monomer coordinates, z = 0 (reduced units).
    box_length : float
        Side L of the box.
    constants : ModelConstants, optional
        Pair and bond constants; the shipped ``forcefield/model.yaml`` by default.
    population : RingPopulation, optional
        The recipe the rings were sampled from, if any.
    seed : int, optional
        The seed they were sampled and placed with, if any.

    Attributes
    ----------
    topology : RingTopology
        Ring membership, bonds, angles.
    """

    def __init__(
        self, ring_sizes, ring_K, positions, box_length, constants=None, population=None, seed=None
    ):
        ring_sizes = np.asarray(ring_sizes, dtype=np.int64)
        ring_K = np.asarray(ring_K, dtype=float)
        _check_rings(ring_sizes, ring_K)
        self.topology = RingTopology(ring_sizes, ring_K)
        self.constants = constants if constants is not None else ModelConstants.default()
        self.population = population
        self.seed = seed
        self.box_length = float(box_length)
        self.positions = _check_positions(positions, self.topology.n_monomers)

    @classmethod
    def from_arrays(cls, ring_sizes, ring_K, box_length, positions=None, constants=None, seed=0):
        """Assembly of explicit rings.

        Parameters
        ----------
        ring_sizes : array-like of int, shape (n_rings,)
        ring_K : array-like of float, shape (n_rings,) or scalar
        box_length : float
        positions : ndarray, shape (N, 3), optional
            If omitted, the rings are placed as regular polygons at random
            orientations on a lattice without overlaps (seeded by ``seed``).
        constants : ModelConstants, optional
        seed : int
            Seed of the placement when ``positions`` is omitted.
        """
        ring_sizes = np.asarray(ring_sizes, dtype=np.int64)
        ring_K = np.broadcast_to(np.asarray(ring_K, dtype=float), ring_sizes.shape).copy()
        constants = constants if constants is not None else ModelConstants.default()
        if positions is None:
            positions = place_rings(ring_sizes, box_length, constants, np.random.default_rng(seed))
        return cls(ring_sizes, ring_K, positions, box_length, constants, seed=seed)

    @classmethod
    def generate(
        cls,
        system="M0",
        n_rings=None,
        mean_monomers=None,
        density=None,
        packing_fraction=None,
        seed=0,
        placement="lattice",
        **population_overrides,
    ):
        """Sample a population and place it as regular polygons at low density.

        Parameters
        ----------
        system : str or RingPopulation
            A shipped parameter set (``"M0"``, ``"K30"``, ``"P30"``) or a recipe.
        n_rings, mean_monomers : int, optional
            Override the set's values.
        density : float, optional
            Monomer number density rho = N / L^2. Give at most one of ``density``
            and ``packing_fraction``.
        packing_fraction : float, optional
            Disk packing fraction phi_0 = sum pi (R + 1/2)^2 / L^2 with R each
            polygon's circumradius; 0.68 if neither is given (SPEC section 2).
        seed : int
            Seeds both the population and the placement.
        placement : {"lattice", "random"}
            Ring centres start on a square lattice or at random (a disordered
            packing); overlaps are then removed (:func:`~openmm_rings.geometry.place_disks`).
        **population_overrides
            Other :class:`RingPopulation` fields (``mean_stiffness``,
            ``size_polydispersity``, ``stiffness_polydispersity``).
        """
        if isinstance(system, RingPopulation):
            population = system
        else:
            population = RingPopulation.named(
                system, n_rings=n_rings, mean_monomers=mean_monomers, **population_overrides
            )
        rng = np.random.default_rng(seed)
        sizes, stiffness = population.sample(rng)
        constants = ModelConstants.default()
        length = box_length_for(sizes, constants, density, packing_fraction)
        positions = place_rings(sizes, length, constants, rng, placement)
        return cls(sizes, stiffness, positions, length, constants, population, seed)

    @property
    def ring_sizes(self):
        """Monomers per ring, shape (n_rings,)."""
        return self.topology.ring_sizes

    @property
    def ring_K(self):
        """Bending stiffness per ring, shape (n_rings,)."""
        return self.topology.ring_K

    @property
    def ring_index(self):
        """Ring of each monomer, shape (N,)."""
        return self.topology.ring_index

    @property
    def n_monomers(self):
        """Total number of monomers N."""
        return self.topology.n_monomers

    @property
    def density(self):
        """Monomer number density N / L^2 of the stored state."""
        return self.n_monomers / self.box_length**2

    def to_openmm(self, box_length=None, energy_scale=1.0):
        """The OpenMM System of this assembly (see :func:`openmm_rings.system.build_system`).

        Parameters
        ----------
        box_length : float, optional
            Default periodic box side; the stored state's by default.
        energy_scale : float
            Factor multiplying every energy term.
        """
        length = self.box_length if box_length is None else box_length
        return build_system(self.topology, self.constants, length, energy_scale)

    def _state(self, positions, box_length):
        """The given configuration, or the stored one where an argument is None."""
        return (self.positions if positions is None else positions,
                self.box_length if box_length is None else box_length)

    def evaluate(self, positions=None, box_length=None):
        """Energy, forces, pressure and monomer virial in double precision (numpy).

        Parameters
        ----------
        positions : ndarray, shape (N, 3), optional
            The stored state's by default.
        box_length : float, optional

        Returns
        -------
        openmm_rings.reference.Evaluation
        """
        positions, length = self._state(positions, box_length)
        return reference.evaluate(self.topology, self.constants, positions, length)

    def hessian(self, positions=None, box_length=None):
        """The exact Hessian of the energy over the x, y coordinates (float64, sparse).

        Parameters
        ----------
        positions : ndarray, shape (N, 3), optional
            The stored state's by default.
        box_length : float, optional

        Returns
        -------
        scipy.sparse.csr_matrix, shape (2N, 2N)
            Ordered (x_0, y_0, x_1, ...), reduced units (:mod:`openmm_rings.hessian`).
        """
        positions, length = self._state(positions, box_length)
        return hessian.hessian(self.topology, self.constants, positions, length)

    def evaluate_openmm(self, positions=None, box_length=None, platform_name="Reference"):
        """Energies and forces computed by an OpenMM platform (for cross-checks).

        Parameters
        ----------
        positions : ndarray, shape (N, 3), optional
        box_length : float, optional
        platform_name : str
            ``"Reference"``, ``"CPU"``, ``"OpenCL"`` or ``"CUDA"``.

        Returns
        -------
        openmm_rings.platform.PlatformEvaluation
        """
        positions, length = self._state(positions, box_length)
        context = platform.create_context(self.to_openmm(length), platform=platform_name)
        platform.set_configuration(context, wrap(positions, length) * [1, 1, 0], length)
        return platform.read_evaluation(context)


def box_length_for(ring_sizes, constants, density=None, packing_fraction=None):
    """Box side for a target monomer density or disk packing fraction.

    Parameters
    ----------
    ring_sizes : ndarray of int, shape (n_rings,)
    constants : ModelConstants
    density : float, optional
        rho = N / L^2.
    packing_fraction : float, optional
        phi_0 = sum pi (R + sigma/2)^2 / L^2 (default 0.68 when neither is given).

    Returns
    -------
    float
    """
    if density is not None and packing_fraction is not None:
        raise ParameterError("density", "give either density or packing_fraction, not both")
    if density is not None:
        if not density > 0:
            raise ParameterError("density", f"must be > 0, got {density}")
        return float(np.sqrt(ring_sizes.sum() / density))
    phi = DEFAULT_PACKING_FRACTION if packing_fraction is None else packing_fraction
    if not 0 < phi < 0.9:
        raise ParameterError("packing_fraction", f"must be in (0, 0.9), got {phi}")
    radius = circumradius(ring_sizes, constants.equilibrium_bond_length()) + 0.5 * constants.sigma
    return float(np.sqrt(np.pi * np.sum(radius**2) / phi))


def place_rings(ring_sizes, box_length, constants, rng, placement="lattice"):
    """Regular polygons at random orientations, placed without overlap.

    The polygon side is the equilibrium bond length, so every isolated ring starts
    at its own minimum. Disks of radius R + 2^(1/6) sigma / 2 around each polygon
    are kept apart, so no two monomers of different rings interact.

    Parameters
    ----------
    ring_sizes : ndarray of int, shape (n_rings,)
    box_length : float
    constants : ModelConstants
    rng : numpy.random.Generator
    placement : {"lattice", "random"}
        Start of the ring centres (see :func:`~openmm_rings.geometry.place_disks`).

    Returns
    -------
    ndarray, shape (N, 3)
        Positions wrapped into [0, L), z = 0.
    """
    bond = constants.equilibrium_bond_length()
    radii = circumradius(ring_sizes, bond)
    centers = place_disks(radii + 0.5 * constants.wca_cutoff, box_length, rng, start=placement)
    angles = rng.uniform(0.0, 2.0 * np.pi, size=len(ring_sizes))
    xy = np.concatenate(
        [
            regular_polygon(n, bond, c, t)
            for n, c, t in zip(ring_sizes.tolist(), centers, angles, strict=False)
        ]
    )
    return np.column_stack([wrap(xy, box_length), np.zeros(len(xy))])


def _check_rings(ring_sizes, ring_K):
    if ring_sizes.ndim != 1 or len(ring_sizes) == 0:
        raise ParameterError("ring_sizes", "must be a non-empty 1-D array")
    if ring_sizes.min() < MIN_RING_SIZE:
        raise ParameterError(
            "ring_sizes",
            f"every ring needs at least {MIN_RING_SIZE} monomers, got {ring_sizes.min()}",
        )
    if ring_K.shape != ring_sizes.shape:
        raise ParameterError("ring_K", f"must have one value per ring ({len(ring_sizes)})")
    if not np.all(ring_K > 0):
        raise ParameterError("ring_K", "every stiffness must be > 0")


def _check_positions(positions, n_monomers):
    positions = np.array(positions, dtype=float)
    if positions.shape != (n_monomers, 3):
        raise ParameterError(
            "positions", f"must have shape ({n_monomers}, 3), got {positions.shape}"
        )
    if np.any(positions[:, 2] != 0.0):
        raise ParameterError("positions", "z must be exactly 0 (the model is two-dimensional)")
    return positions
