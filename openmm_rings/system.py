"""The OpenMM System of a ring assembly: WCA, FENE and per-angle cosine bending.

Each force's expression and parameters come from its term's module in
:mod:`openmm_rings.potential`. Reduced units map onto OpenMM's as sigma -> 1 nm,
epsilon -> 1 kJ/mol, monomer mass -> 1 amu, so numbers pass through unchanged; units
are stripped at the API boundary (:mod:`openmm_rings.platform`).

Force groups: 0 WCA (``CustomNonbondedForce``, ``CutoffPeriodic``, no exclusions),
1 FENE (``CustomBondForce``), 2 bending (``CustomAngleForce`` with a per-angle K).
"""

import openmm

from openmm_rings.model import WCA_CUTOFF_FACTOR
from openmm_rings.potential import bending, fene, wca

WCA_GROUP, FENE_GROUP, BEND_GROUP = 0, 1, 2
FORCE_GROUPS = {"wca": WCA_GROUP, "fene": FENE_GROUP, "bend": BEND_GROUP}

BOX_HEIGHT = 3.0
"""Box side along z. Monomers sit at z = 0; OpenMM needs Lz >= 2 x cutoff (2.245)."""


def build_system(topology, constants, box_length, energy_scale=1.0):
    """Build the OpenMM System of an assembly.

    Parameters
    ----------
    topology : openmm_rings.topology.RingTopology
        Rings, bonds and angles.
    constants : openmm_rings.model.ModelConstants
        Pair and bond constants.
    box_length : float
        Side L of the periodic square box (reduced units).
    energy_scale : float
        Factor multiplying every energy term. Athermal minima do not depend on it;
        a large factor lowers the relative weight of fixed-point force rounding on
        GPU/OpenCL platforms. Forces and energies read back are divided by it in
        :mod:`openmm_rings.platform`.

    Returns
    -------
    openmm.System
    """
    system = openmm.System()
    for _ in range(topology.n_monomers):
        system.addParticle(constants.mass)
    system.setDefaultPeriodicBoxVectors(
        openmm.Vec3(box_length, 0, 0), openmm.Vec3(0, box_length, 0), openmm.Vec3(0, 0, BOX_HEIGHT)
    )

    pair = openmm.CustomNonbondedForce(wca.EXPRESSION)
    for name, value in wca.parameters(constants, energy_scale).items():
        pair.addGlobalParameter(name, value)
    pair.setNonbondedMethod(openmm.CustomNonbondedForce.CutoffPeriodic)
    pair.setCutoffDistance(WCA_CUTOFF_FACTOR * constants.sigma)
    pair.setUseSwitchingFunction(False)
    pair.setUseLongRangeCorrection(False)
    for _ in range(topology.n_monomers):
        pair.addParticle([])
    pair.setForceGroup(WCA_GROUP)
    system.addForce(pair)

    bond = openmm.CustomBondForce(fene.EXPRESSION)
    for name, value in fene.parameters(constants, energy_scale).items():
        bond.addGlobalParameter(name, value)
    bond.setUsesPeriodicBoundaryConditions(True)
    for i, j in topology.bonds.tolist():
        bond.addBond(i, j, [])
    bond.setForceGroup(FENE_GROUP)
    system.addForce(bond)

    bend = openmm.CustomAngleForce(bending.EXPRESSION)
    bend.addPerAngleParameter("K")
    bend.setUsesPeriodicBoundaryConditions(True)
    for (i, j, k), stiffness in zip(
        topology.angles.tolist(), topology.angle_K * energy_scale, strict=False
    ):
        bend.addAngle(i, j, k, [float(stiffness)])
    bend.setForceGroup(BEND_GROUP)
    system.addForce(bend)
    return system
