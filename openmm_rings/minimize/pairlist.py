"""The WCA term as a bond force over a Verlet pair list.

OpenMM's ``CustomNonbondedForce`` on CUDA and OpenCL works on 32 x 32 tiles of atoms.
In two dimensions, with a cutoff of 2^(1/6), each monomer has a handful of neighbours,
so almost all of a tile's pair distances are wasted: on a CPU through pocl the WCA term
costs ~0.9 ms of a 1.1 ms force evaluation at N = 2048, the bonds and angles 10 us.
A ``CustomBondForce`` over the pairs within ``cutoff + skin`` gives the same forces for
a few per cent of that, as long as no pair outside the list comes within the cutoff.

Validity test: the list holds every pair closer than R = cutoff + skin at the
reference positions x0 in box L0. Scaled affinely to the current box L, those pairs
are still at least R L / L0 apart, so a pair outside the list is inside the cutoff
only if one of its monomers has moved more than d = (R L / L0 - cutoff) / 2 from its
scaled reference. The minimizers test each x and y component against d / sqrt(2) at
every iteration (:data:`DISPLACEMENT_FLAG`) and stop for a rebuild when any exceeds it.
For that test to need no minimum image, positions are loaded in the periodic image
nearest their scaled reference (:meth:`VerletPairList.nearest_images`). A rebuild
needs ``Context.reinitialize`` (the bond set is fixed in a context): ~0.5 s on OpenCL
through pocl, a few ms on Reference.
"""

import numpy as np
import openmm
from scipy.spatial import cKDTree

from openmm_rings.geometry import wrap

DISPLACEMENT_FLAG = "step(abs(x - rescale*x0) - reach)*mask"
"""Per-DOF flag: 1 where a component moved past ``reach`` from its scaled reference.

Globals ``rescale`` (L / L0) and ``reach`` (allowed displacement per component);
per-DOF ``x0`` (reference positions) and ``mask`` (1, 1, 0).
"""

NO_LIMIT = 1e300
"""``reach`` when the System keeps its ``CustomNonbondedForce`` (nothing to test)."""


def find_nonbonded(system):
    """Index of the System's only ``CustomNonbondedForce``."""
    found = [k for k in range(system.getNumForces())
             if isinstance(system.getForce(k), openmm.CustomNonbondedForce)]
    if len(found) != 1:
        raise ValueError(f"expected one CustomNonbondedForce, found {len(found)}")
    return found[0]


def pair_bond_force(nonbonded, pairs):
    """A ``CustomBondForce`` equal to a parameterless ``CustomNonbondedForce`` on ``pairs``.

    Parameters
    ----------
    nonbonded : openmm.CustomNonbondedForce
        Cutoff force without per-particle parameters, exclusions or switching.
    pairs : ndarray of int, shape (M, 2)

    Returns
    -------
    openmm.CustomBondForce
        Energy ``step(cutoff - r) * E(r)``, same global parameters and force group,
        periodic.
    """
    if nonbonded.getNumPerParticleParameters() or nonbonded.getNumExclusions():
        raise ValueError("only parameterless CustomNonbondedForces without exclusions")
    if nonbonded.getUseSwitchingFunction():
        raise ValueError("switching functions are not supported")
    main, _, definitions = nonbonded.getEnergyFunction().partition(";")
    cutoff = nonbonded.getCutoffDistance().value_in_unit(openmm.unit.nanometer)
    expression = f"step({cutoff!r} - r)*({main})"
    if definitions:
        expression += ";" + definitions
    force = openmm.CustomBondForce(expression)
    for k in range(nonbonded.getNumGlobalParameters()):
        force.addGlobalParameter(nonbonded.getGlobalParameterName(k),
                                 nonbonded.getGlobalParameterDefaultValue(k))
    force.setUsesPeriodicBoundaryConditions(True)
    force.setForceGroup(nonbonded.getForceGroup())
    for i, j in pairs.tolist():
        force.addBond(i, j, [])
    return force


class VerletPairList:
    """Pairs within ``cutoff + skin`` standing in for a System's ``CustomNonbondedForce``.

    Parameters
    ----------
    system : openmm.System
        Modified in place: its ``CustomNonbondedForce`` is replaced by a
        ``CustomBondForce`` (:func:`pair_bond_force`) at every :meth:`build`.
    skin : float
        Extra list radius beyond the cutoff (reduced units).
    exclude : ndarray of int, shape (M, 2), optional
        Pairs whose interaction another force carries (see
        :func:`openmm_rings.minimize.fused.fuse_ring_terms`); never listed.

    Attributes
    ----------
    cutoff : float
    reference : ndarray, shape (N, 3)
        Positions the list was built from (as loaded into the context).
    reference_box : float
        Box side L0 at the build.
    n_pairs : int
    """

    def __init__(self, system, skin, exclude=None):
        if not skin > 0:
            raise ValueError(f"skin must be > 0, got {skin}")
        self.system = system
        self.skin = float(skin)
        self._n = system.getNumParticles()
        self._excluded = None if exclude is None else _pair_keys(exclude, self._n)
        self._nonbonded = openmm.XmlSerializer.clone(system.getForce(find_nonbonded(system)))
        self._index = find_nonbonded(system)
        self.cutoff = self._nonbonded.getCutoffDistance().value_in_unit(openmm.unit.nanometer)
        self.reference = None
        self.reference_box = None
        self.n_pairs = 0

    def build(self, positions, box_length):
        """Replace the pair force by one over the pairs of this configuration.

        Parameters
        ----------
        positions : ndarray, shape (N, 3)
            Positions as they will be loaded into the context (they become the
            reference).
        box_length : float
        """
        xy = wrap(np.asarray(positions, dtype=float)[:, :2], box_length)
        pairs = cKDTree(xy, boxsize=box_length).query_pairs(
            self.cutoff + self.skin, output_type="ndarray")
        if self._excluded is not None and len(pairs):
            pairs = pairs[~np.isin(_pair_keys(pairs, self._n), self._excluded)]
        self.system.removeForce(self._index)
        self._index = self.system.addForce(pair_bond_force(self._nonbonded, pairs))
        self.reference = np.array(positions, dtype=float)
        self.reference_box = float(box_length)
        self.n_pairs = len(pairs)

    def nearest_images(self, positions, box_length):
        """Positions shifted by whole box lengths to the image nearest the scaled reference.

        Parameters
        ----------
        positions : ndarray, shape (N, 3)
        box_length : float

        Returns
        -------
        shifted : ndarray, shape (N, 3)
        displacement : float
            Largest x or y component of ``shifted`` minus the scaled reference.
        """
        scaled = self.reference[:, :2] * (box_length / self.reference_box)
        xy = np.asarray(positions, dtype=float)[:, :2]
        images = np.round((scaled - xy) / box_length)
        shifted = np.array(positions, dtype=float)
        moved = np.any(images != 0, axis=1)
        shifted[moved, :2] += box_length * images[moved]
        return shifted, float(np.max(np.abs(shifted[:, :2] - scaled), initial=0.0))

    def reach(self, box_length):
        """Allowed displacement per x or y component from the scaled reference.

        Parameters
        ----------
        box_length : float
            Current side L.

        Returns
        -------
        float
            ``(R L / L0 - cutoff) / (2 sqrt 2)``; negative when compression alone
            has used up the skin.
        """
        scale = box_length / self.reference_box
        return ((self.cutoff + self.skin) * scale - self.cutoff) / (2.0 * np.sqrt(2.0))


def _pair_keys(pairs, n):
    pairs = np.sort(np.asarray(pairs, dtype=np.int64), axis=1)
    return pairs[:, 0] * n + pairs[:, 1]
