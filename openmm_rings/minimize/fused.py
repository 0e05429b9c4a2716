"""The bonded terms fused into ring segments, written on coordinates.

On CUDA and OpenCL every bonded interaction adds its force to each of its atoms with
three 64-bit atomic adds and a fence, and evaluates its energy expression with
``distance``, ``angle`` and the transcendental functions of the System's forms. On a
CPU through pocl these are the whole cost of a force evaluation. One
``CustomCompoundBondForce`` term per segment of m consecutive monomers of a ring
(m + 2 particles: the segment and one neighbour on each side) carries, for each
monomer of the segment, its bending angle and the bond to its successor with that
bond's WCA term; it is written on the x, y coordinates, so the only transcendental
call per monomer is FENE's log. Each term's part comes from its module in
:mod:`openmm_rings.potential` (``segment_term``). With u_i the bond vectors of the
segment and q_i = |u_i|^2, the energy of a segment is (SPEC section 1, energies scaled
by s)

    sum_j  -eps k_F R_F^2 ln(1 - q_j / (R_F sigma)^2)
         + [q_j < r_c^2] (4 eps (s6_j^2 - s6_j) + eps),   s6_j = (sigma^2 / q_j)^3
         + K_j (1 - u_{j-1} . u_j / sqrt(q_{j-1} q_j))

The force is not periodic: positions must keep every ring contiguous
(:func:`contiguous_rings`); with no nonbonded force OpenMM never reorders or
re-images atoms, so rings stay contiguous during a minimization. z is left out: the
z force is exactly 0. The WCA term of bonded pairs is carried here, so the Verlet
list must exclude them.
"""

import numpy as np
import openmm

from openmm_rings.geometry import minimum_image
from openmm_rings.potential import bending, fene, wca


def fuse_ring_terms(system, topology, constants, segment, energy_scale=1.0):
    """Replace the System's FENE and bending forces by fused segment forces.

    Parameters
    ----------
    system : openmm.System
        Built by :func:`openmm_rings.system.build_system`; its ``CustomBondForce``
        and ``CustomAngleForce`` are removed and the segment forces added (in the
        bond force's group).
    topology : openmm_rings.topology.RingTopology
        Rings; monomers of a ring consecutive.
    constants : openmm_rings.model.ModelConstants
    segment : int
        Monomers per term m (1 <= m <= smallest ring - 2). A ring whose size is not
        a multiple of m ends with one shorter segment.
    energy_scale : float
        Factor on every energy.

    Returns
    -------
    ndarray of int, shape (N, 2)
        The bonded pairs, whose WCA term the segment forces carry.
    """
    if not 1 <= segment <= int(topology.ring_sizes.min()) - 2:
        raise ValueError(f"segment must be in [1, smallest ring - 2], got {segment}")
    parameters = {**wca.parameters(constants, energy_scale),
                  **fene.parameters(constants, energy_scale), "rc": constants.wca_cutoff}
    stiffness = topology.angle_K * energy_scale
    kinds = (openmm.CustomBondForce, openmm.CustomAngleForce)
    replaced = [k for k in range(system.getNumForces()) if isinstance(system.getForce(k), kinds)]
    if len(replaced) != 2:
        raise ValueError("expected one CustomBondForce and one CustomAngleForce")
    group = system.getForce(replaced[0]).getForceGroup()
    for k in reversed(replaced):
        system.removeForce(k)
    for length, particles in sorted(_segments(topology, segment).items()):
        force = openmm.CustomCompoundBondForce(length + 2, segment_energy(length))
        for name, value in parameters.items():
            force.addGlobalParameter(name, value)
        for j in range(1, length + 1):
            force.addPerBondParameter(f"K{j}")
        for members in particles:
            force.addBond(members, stiffness[members[1:-1]].tolist())
        force.setForceGroup(group)
        system.addForce(force)
    return topology.bonds.copy()


def segment_energy(length):
    """Lepton expression of one segment of ``length`` monomers (particles p1 ... p(length+2)).

    Bond vector u_i runs from particle p(i+1) to p(i+2), i = 0 ... length; monomer j
    (particle p(j+1)) has the angle between u_(j-1) and u_j and the bond u_j.
    """
    terms, definitions = [], []
    for j in range(1, length + 1):
        for term in (fene, wca, bending):
            expression, needs = term.segment_term(j)
            terms.append(expression)
            definitions += needs
    definitions += [f"q{i} = ux{i}^2 + uy{i}^2" for i in range(length + 1)]
    definitions += [f"u{axis}{i} = {axis}{i + 2} - {axis}{i + 1}"
                    for i in range(length + 1) for axis in "xy"]
    return "; ".join([" + ".join(terms), *definitions])


def contiguous_rings(positions, topology, box_length):
    """Coordinates with every ring unwrapped: successive monomers at minimum image.

    Parameters
    ----------
    positions : ndarray, shape (N, 3)
    topology : openmm_rings.topology.RingTopology
    box_length : float

    Returns
    -------
    ndarray, shape (N, 3)
        Each ring's first monomer where it was; the others shifted by whole box
        lengths to follow it bond by bond (monomers that need no shift are untouched,
        bit for bit).
    """
    positions = np.asarray(positions, dtype=float)
    xy = positions[:, :2]
    steps = minimum_image(np.diff(xy, axis=0), box_length)
    first = topology.ring_offsets
    steps[first[1:] - 1] = 0.0
    walk = np.vstack([np.zeros((1, 2)), np.cumsum(steps, axis=0)])
    start = np.repeat(first, topology.ring_sizes)
    shift = np.round((xy[start] + walk - walk[start] - xy) / box_length)
    out = positions.copy()
    moved = np.any(shift != 0, axis=1)
    out[moved, :2] += box_length * shift[moved]
    return out


def _segments(topology, segment):
    """Particle lists of every segment, keyed by segment length."""
    segments = {}
    rings = zip(topology.ring_offsets.tolist(), topology.ring_sizes.tolist(), strict=True)
    for offset, size in rings:
        for start in range(0, size, segment):
            count = min(segment, size - start)
            members = [offset + (start + k) % size for k in range(-1, count + 1)]
            segments.setdefault(count, []).append(members)
    return segments
