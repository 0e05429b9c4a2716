"""The ring model's potential terms, each defined once (SPEC section 1).

Every term lives in one module that says everything about itself: its OpenMM energy
expression (what :mod:`openmm_rings.system` builds the design card's forces from), its
part of a fused ring segment (:mod:`openmm_rings.minimize.fused`), and its float64
energy, forces, virial and Hessian blocks (what :mod:`openmm_rings.reference` and
:mod:`openmm_rings.hessian` sum). A platform's force and the numpy yardstick can
therefore not drift apart: both derive from the same module.

- :mod:`.wca`: the shifted WCA repulsion between all monomer pairs (a central pair term),
- :mod:`.fene`: the FENE bond between ring neighbours (a central pair term),
- :mod:`.bending`: ``K (1 + cos theta)`` at every angle (a three-body term).

Central pair terms are written as functions of q = r^2 (:mod:`.central`), which keeps
the square root out of the forces and the Hessian.
"""

from openmm_rings.potential import bending, fene, wca
from openmm_rings.potential.central import CentralTerms

__all__ = ["CentralTerms", "bending", "fene", "wca"]
