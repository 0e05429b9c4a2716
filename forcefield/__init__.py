"""Named parameter sets of the ring model, shipped as YAML data files.

The files are installed as the package ``openmm_rings.forcefield``; load them with
:func:`openmm_rings.forcefield.load_parameter_set` rather than opening them by path.
"""

from importlib import resources

import yaml

_MODEL_FILE = "model.yaml"


def available_parameter_sets():
    """Names of the shipped parameter sets.

    Returns
    -------
    list of str
        Sorted labels, e.g. ``["K30", "M0", "P30"]``.
    """
    files = resources.files(__name__).iterdir()
    return sorted(
        f.name[: -len(".yaml")] for f in files if f.name.endswith(".yaml") and f.name != _MODEL_FILE
    )


def _read(filename):
    with resources.files(__name__).joinpath(filename).open("r") as handle:
        return yaml.safe_load(handle)


def load_model_constants():
    """The model constants (epsilon, sigma, fene_k, fene_r_max, mass) as a dict."""
    return _read(_MODEL_FILE)


def load_parameter_set(name):
    """One named parameter set as a dict.

    Parameters
    ----------
    name : str
        Label of a shipped set (case-sensitive), see :func:`available_parameter_sets`.

    Raises
    ------
    KeyError
        If no set of that name is shipped; the message lists those that are.
    """
    names = available_parameter_sets()
    if name not in names:
        raise KeyError(f"unknown parameter set {name!r}; available: {', '.join(names)}")
    return _read(f"{name}.yaml")
