"""Imports stay light: the array-level analysis does not load OpenMM."""

import subprocess
import sys


def _loaded_after(statement):
    code = f"import sys\n{statement}\nprint(sorted(sys.modules))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    return out.stdout


def test_importing_the_analysis_library_does_not_load_openmm():
    loaded = _loaded_after("import openmm_rings.analysis")
    assert "'openmm'" not in loaded
    assert "'matplotlib'" not in loaded


def test_the_package_names_still_resolve_on_first_use():
    loaded = _loaded_after("from openmm_rings import Assembly, ParameterError, minimize")
    assert "'openmm'" in loaded
