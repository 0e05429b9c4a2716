"""The minimizer's force representation (Verlet pair list, fused ring segments) against numpy."""

import numpy as np
import openmm
import pytest

from openmm_rings.geometry import minimum_image
from openmm_rings.minimize.device import DevicePhase
from openmm_rings.minimize.fused import contiguous_rings
from openmm_rings.platform import read_evaluation, set_configuration


def _device_forces(device, positions, box_length):
    device.pairs.build(positions, box_length)
    context = openmm.Context(device.system, openmm.VerletIntegrator(0.001),
                             device._platform, device._properties)
    set_configuration(context, positions, box_length)
    return read_evaluation(context, device.energy_scale)


@pytest.mark.parametrize("segment", [0, 1, 4, 14])
def test_forces_match_numpy(overlapping, platform_name, segment):
    """Pair list + fused segments give the numpy forces and energy.

    Tolerances: 1e-12 of the largest force component (|F| up to ~1e3 here; fixed-point
    rounding at energy scale 1024 is ~1e-12 absolute) and 1e-12 relative on energy.
    """
    assembly, positions, length = overlapping
    device_phase = DevicePhase(assembly, platform=platform_name, segment=segment)
    loaded = contiguous_rings(positions, assembly.topology, length)
    device = _device_forces(device_phase, loaded, length)
    ref = assembly.evaluate(positions, length)
    scale = np.abs(ref.forces).max()
    np.testing.assert_allclose(device.forces[:, :2], ref.forces[:, :2], rtol=0, atol=1e-12 * scale)
    assert device.energy == pytest.approx(ref.energy, rel=1e-12)
    assert np.all(device.forces[:, 2] == 0.0)


def test_pair_list_excludes_bonded_pairs(overlapping):
    """With fused segments the list holds no bonded pair; without, it holds all of them."""
    assembly, positions, length = overlapping
    bonded = {tuple(sorted(b)) for b in assembly.topology.bonds.tolist()}
    for segment, expected in ((4, 0), (0, len(bonded))):
        device = DevicePhase(assembly, platform="Reference", segment=segment)
        device.pairs.build(positions, length)
        force = device.system.getForce(device.system.getNumForces() - 1)
        pairs = {tuple(sorted(force.getBondParameters(k)[:2])) for k in range(force.getNumBonds())}
        assert len(pairs & bonded) == expected


def test_contiguous_rings(overlapping):
    """Successive monomers of a ring end up at minimum image, shifted by whole box sides.

    Tolerance: 1e-12 on the bond vectors and on the shifts in units of L.
    """
    assembly, positions, length = overlapping
    out = contiguous_rings(positions, assembly.topology, length)
    bonds = assembly.topology.bonds
    d = out[bonds[:, 1], :2] - out[bonds[:, 0], :2]
    np.testing.assert_allclose(d, minimum_image(d, length), rtol=0, atol=1e-12)
    shifts = (out[:, :2] - positions[:, :2]) / length
    np.testing.assert_allclose(shifts, np.round(shifts), rtol=0, atol=1e-12)
    unshifted = np.all(np.round(shifts) == 0, axis=1)
    assert np.array_equal(out[unshifted], positions[unshifted])
