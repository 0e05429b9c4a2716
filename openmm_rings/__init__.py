"""openmm-rings: athermal quasistatic compression of 2-D deformable ring polymers.

Reduced Lennard-Jones units throughout (sigma = epsilon = monomer mass = 1).
"""

from openmm_rings.assembly import Assembly
from openmm_rings.errors import BondBrokenError, ParameterError
from openmm_rings.minimize import minimize
from openmm_rings.model import ModelConstants
from openmm_rings.population import RingPopulation
from openmm_rings.reference import Evaluation

__all__ = [
    "Assembly",
    "BondBrokenError",
    "Evaluation",
    "ModelConstants",
    "ParameterError",
    "RingPopulation",
    "minimize",
]
__version__ = "0.1.0"
