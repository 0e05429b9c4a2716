"""The OpenMM System of a ring assembly: WCA, FENE and per-angle cosine bending.

Reduced units map onto OpenMM's as sigma -> 1 nm, epsilon -> 1 kJ/mol, monomer
mass -> 1 amu, so numbers pass through unchanged; units are stripped at the API
boundary (:mod:`openmm_rings.platform`).

Force groups: 0 WCA (``CustomNonbondedForce``, ``CutoffPeriodic``, no exclusions),
1 FENE (``CustomBondForce``), 2 bending (``CustomAngleForce`` with a per-angle K).
"""

import openmm

from openmm_rings.model import WCA_CUTOFF_FACTOR

WCA_GROUP, FENE_GROUP, BEND_GROUP = 0, 1, 2
FORCE_GROUPS = {"wca": WCA_GROUP, "fene": FENE_GROUP, "bend": BEND_GROUP}

BOX_HEIGHT = 3.0
"""Box side along z. Monomers sit at z = 0; OpenMM needs Lz >= 2 x cutoff (2.245)."""

# FENE written as -2 k R^2 log(sqrt(1 - (r/R)^2)): the same function as
# -k R^2 log(1 - (r/R)^2) below R_F, but past R_F its force is NaN as well as its
# energy, so a broken bond can never pass silently as a finite force.
_FENE = "-2*eps*kF*RF^2*log(sqrt(1-(r/(RF*sig))^2))"
_WCA = "4*eps*(sr6^2-sr6)+eps; sr6=(sig/r)^6"
_BEND = "K*(1+cos(theta))"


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
    eps = constants.epsilon * energy_scale
    system = openmm.System()
    for _ in range(topology.n_monomers):
        system.addParticle(constants.mass)
    system.setDefaultPeriodicBoxVectors(
        openmm.Vec3(box_length, 0, 0), openmm.Vec3(0, box_length, 0), openmm.Vec3(0, 0, BOX_HEIGHT)
    )

    wca = openmm.CustomNonbondedForce(_WCA)
    wca.addGlobalParameter("eps", eps)
    wca.addGlobalParameter("sig", constants.sigma)
    wca.setNonbondedMethod(openmm.CustomNonbondedForce.CutoffPeriodic)
    wca.setCutoffDistance(WCA_CUTOFF_FACTOR * constants.sigma)
    wca.setUseSwitchingFunction(False)
    wca.setUseLongRangeCorrection(False)
    for _ in range(topology.n_monomers):
        wca.addParticle([])
    wca.setForceGroup(WCA_GROUP)
    system.addForce(wca)

    fene = openmm.CustomBondForce(_FENE)
    fene.addGlobalParameter("eps", eps)
    fene.addGlobalParameter("kF", constants.fene_k)
    fene.addGlobalParameter("RF", constants.fene_r_max)
    fene.addGlobalParameter("sig", constants.sigma)
    fene.setUsesPeriodicBoundaryConditions(True)
    for i, j in topology.bonds.tolist():
        fene.addBond(i, j, [])
    fene.setForceGroup(FENE_GROUP)
    system.addForce(fene)

    bend = openmm.CustomAngleForce(_BEND)
    bend.addPerAngleParameter("K")
    bend.setUsesPeriodicBoundaryConditions(True)
    for (i, j, k), stiffness in zip(
        topology.angles.tolist(), topology.angle_K * energy_scale, strict=False
    ):
        bend.addAngle(i, j, k, [float(stiffness)])
    bend.setForceGroup(BEND_GROUP)
    system.addForce(bend)
    return system
