"""Packaging for openmm-rings.

The parameter sets live in the top-level ``forcefield/`` folder (data beside the
code, as the design card lays out) and install as ``openmm_rings.forcefield``.
"""

from setuptools import find_packages, setup

setup(
    packages=find_packages(include=["openmm_rings", "openmm_rings.*"])
    + ["openmm_rings.forcefield"],
    package_dir={"openmm_rings.forcefield": "forcefield"},
    package_data={"openmm_rings.forcefield": ["*.yaml"]},
)
