"""Ring populations: how many rings, of which sizes and stiffnesses (SPEC section 1).

A :class:`RingPopulation` is the recipe; :meth:`RingPopulation.sample` draws one
realisation (ring sizes and per-ring bending stiffness) from a seeded generator.
"""

from dataclasses import asdict, dataclass, fields

import numpy as np

from openmm_rings import forcefield
from openmm_rings.errors import ParameterError

MIN_RING_SIZE = 6
"""Fewest monomers a ring may have. Smaller polygons have no interior to buckle
into, and below four monomers non-bonded WCA acts inside the ring itself."""

MAX_UNIFORM_POLYDISPERSITY = 1.0 / np.sqrt(3.0)
"""A continuous uniform law with relative std above this reaches K <= 0."""


def size_half_width(mean_monomers, polydispersity):
    """Half width h of the integer uniform law on [n - h, n + h] for a size polydispersity.

    The discrete uniform law on 2h + 1 integers has variance h (h + 1) / 3; h is the
    smallest integer whose standard deviation reaches ``polydispersity * mean_monomers``
    (h = 52, sizes 48..152, std 30.3 for n = 100 at 30 %, as in SPEC section 1).

    Parameters
    ----------
    mean_monomers : int
        Mean ring size n.
    polydispersity : float
        Standard deviation over mean.

    Returns
    -------
    int
    """
    target = polydispersity * mean_monomers
    h = np.arange(0, mean_monomers + 1)
    reached = np.sqrt(h * (h + 1) / 3.0) >= target * (1.0 - 1e-12)
    return int(h[np.argmax(reached)]) if reached.any() else mean_monomers


@dataclass(frozen=True)
class RingPopulation:
    """Recipe for the rings of an assembly.

    Parameters
    ----------
    n_rings : int
        Number of rings (>= 1).
    mean_monomers : int
        Mean number of monomers per ring (>= 6).
    mean_stiffness : float
        Mean bending stiffness K (> 0), reduced energy units.
    size_polydispersity : float
        Standard deviation / mean of ring sizes; sizes are uniform over the
        integers [n - h, n + h] (see :func:`size_half_width`). 0 for monodisperse.
    stiffness_polydispersity : float
        Standard deviation / mean of K; K is continuous uniform on
        [K (1 - p sqrt3), K (1 + p sqrt3)], one value per ring. Must be < 1/sqrt3.
    label : str
        Name recorded with the assembly (``"M0"``, ``"K30"``, ``"P30"`` or custom).
    """

    n_rings: int
    mean_monomers: int
    mean_stiffness: float = 100.0
    size_polydispersity: float = 0.0
    stiffness_polydispersity: float = 0.0
    label: str = "custom"

    def __post_init__(self):
        _check_int(self.n_rings, "n_rings", 1)
        _check_int(self.mean_monomers, "mean_monomers", MIN_RING_SIZE)
        if not self.mean_stiffness > 0:
            raise ParameterError("mean_stiffness", f"must be > 0, got {self.mean_stiffness}")
        if not 0 <= self.stiffness_polydispersity < MAX_UNIFORM_POLYDISPERSITY:
            raise ParameterError(
                "stiffness_polydispersity",
                f"must be in [0, {MAX_UNIFORM_POLYDISPERSITY:.4f}) so that every K > 0, "
                f"got {self.stiffness_polydispersity}",
            )
        if not self.size_polydispersity >= 0:
            raise ParameterError(
                "size_polydispersity", f"must be >= 0, got {self.size_polydispersity}"
            )
        smallest = self.mean_monomers - size_half_width(
            self.mean_monomers, self.size_polydispersity
        )
        if smallest < MIN_RING_SIZE:
            raise ParameterError(
                "size_polydispersity",
                f"{self.size_polydispersity} at mean_monomers = {self.mean_monomers} gives "
                f"rings of {smallest} monomers; every ring needs at least {MIN_RING_SIZE}",
            )

    @classmethod
    def named(cls, name, **overrides):
        """A shipped parameter set (``forcefield/NAME.yaml``), optionally overridden.

        Parameters
        ----------
        name : str
            ``"M0"``, ``"K30"``, ``"P30"`` or any other shipped set.
        **overrides
            Any field of :class:`RingPopulation`, e.g. ``n_rings=64``.
        """
        known = {f.name for f in fields(cls)}
        unknown = sorted(set(overrides) - known)
        if unknown:
            raise ParameterError(
                unknown[0], f"unknown parameter; allowed: {', '.join(sorted(known))}"
            )
        try:
            values = forcefield.load_parameter_set(name)
        except KeyError as err:
            raise ParameterError("system", err.args[0]) from None
        values.update({k: v for k, v in overrides.items() if v is not None})
        return cls(**values)

    def as_dict(self):
        """The recipe as a plain dict."""
        return asdict(self)

    def size_range(self):
        """Smallest and largest ring size the recipe can produce, ``(n_min, n_max)``."""
        h = size_half_width(self.mean_monomers, self.size_polydispersity)
        return self.mean_monomers - h, self.mean_monomers + h

    def sample(self, rng):
        """Draw ring sizes and stiffnesses.

        Parameters
        ----------
        rng : numpy.random.Generator
            Seeded generator; the same seed gives the same population.

        Returns
        -------
        ring_sizes : ndarray of int, shape (n_rings,)
        ring_K : ndarray of float, shape (n_rings,)
        """
        n_min, n_max = self.size_range()
        sizes = rng.integers(n_min, n_max + 1, size=self.n_rings)
        half = np.sqrt(3.0) * self.stiffness_polydispersity * self.mean_stiffness
        stiffness = rng.uniform(
            self.mean_stiffness - half, self.mean_stiffness + half, size=self.n_rings
        )
        return sizes.astype(np.int64), stiffness


def _check_int(value, name, minimum):
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise ParameterError(name, f"must be an integer >= {minimum}, got {value!r}")
    if value < minimum:
        raise ParameterError(name, f"must be >= {minimum}, got {value}")
