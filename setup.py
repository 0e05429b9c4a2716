"""Packaging for openmm-rings.

The parameter sets live in the top-level ``forcefield/`` folder (data beside the
code, as the design card lays out) and install as ``openmm_rings.forcefield``;
``openmm_rings/forcefield`` is a symbolic link to it, so a source checkout imports
the same package.
"""

from setuptools import find_packages, setup

setup(
    packages=sorted(
        set(find_packages(include=["openmm_rings", "openmm_rings.*"])) | {"openmm_rings.forcefield"}
    ),
    package_dir={"openmm_rings.forcefield": "forcefield"},
    package_data={"openmm_rings.forcefield": ["*.yaml"]},
)
