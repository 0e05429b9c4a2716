"""openmm-rings: athermal quasistatic compression of 2-D deformable ring polymers.

Reduced Lennard-Jones units throughout (sigma = epsilon = monomer mass = 1).

The names below are imported on first use, so that importing a light part of the
package (the array-level :mod:`openmm_rings.analysis`, the protocol schema) does not
load OpenMM.
"""

import importlib

_EXPORTS = {
    "Assembly": "assembly",
    "BondBrokenError": "errors",
    "Evaluation": "reference",
    "ModelConstants": "model",
    "ParameterError": "errors",
    "RingPopulation": "population",
    "minimize": "minimize",
}

__all__ = sorted(_EXPORTS)
__version__ = "0.1.0"


def __getattr__(name):
    if name not in _EXPORTS:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    return getattr(importlib.import_module(f".{_EXPORTS[name]}", __name__), name)
