"""Validation of a protocol's ``step.minimizer`` section against the engine's signature.

The allowed options are read from :class:`openmm_rings.minimize.Minimizer` and the
chosen method's class, so the schema never drifts from the engine. Each value must
have the type of its default; defaults are filled in, so the resolved protocol
records every minimizer setting.
"""

import inspect

from openmm_rings.errors import ParameterError
from openmm_rings.minimize import METHODS, Minimizer
from openmm_rings.minimize.engine import POLISHES

_NOT_OPTIONS = {"self", "assembly", "platform", "energy_scale", "method_options"}

_TYPE_OF_NONE_DEFAULT = {"switch": 1.0, "max_solves": 1, "pair_list": True}
"""Options whose default None means "the stage's own": a value given must have this type."""


def _parameters(function, skip):
    signature = inspect.signature(function)
    return {
        name: p.default
        for name, p in signature.parameters.items()
        if name not in skip and p.kind is not p.VAR_KEYWORD
    }


def validate_options(raw, path="step.minimizer"):
    """Check minimizer options and fill in their defaults.

    Parameters
    ----------
    raw : dict
        ``{"method": "fire", ...}``; an empty mapping means every default.
    path : str
        Dotted path used in error messages.

    Returns
    -------
    dict
        Every engine and method option, with values as given or defaulted.

    Raises
    ------
    ParameterError
        For an unknown method, an unknown option or a value of the wrong type.
    """
    engine = _parameters(Minimizer.__init__, _NOT_OPTIONS)
    method = raw.get("method", engine["method"])
    if method not in METHODS:
        raise ParameterError(
            f"{path}.method", f"must be one of {', '.join(METHODS)}, got {method!r}"
        )
    polish = raw.get("polish", engine["polish"])
    if polish not in POLISHES:
        raise ParameterError(
            f"{path}.polish", f"must be one of {', '.join(POLISHES)}, got {polish!r}"
        )
    allowed = {**engine, **_parameters(METHODS[method].__init__, _NOT_OPTIONS)}
    resolved = {}
    for name, default in allowed.items():
        value = raw.get(name, default)
        like = _TYPE_OF_NONE_DEFAULT.get(name, default) if default is None else default
        resolved[name] = _typed(value, like, f"{path}.{name}")
    for name in raw:
        if name not in allowed:
            raise ParameterError(
                f"{path}.{name}",
                f"unknown option for method {method!r}; allowed: {', '.join(sorted(allowed))}",
            )
    return resolved


def _typed(value, default, field):
    if value is None or default is None or default is inspect.Parameter.empty:
        return value
    if isinstance(default, bool):
        ok = isinstance(value, bool)
    elif isinstance(default, int):
        ok = isinstance(value, int) and not isinstance(value, bool)
    elif isinstance(default, float):
        ok = isinstance(value, (int, float)) and not isinstance(value, bool)
        value = float(value) if ok else value
    else:
        ok = isinstance(value, type(default))
    if not ok:
        raise ParameterError(
            field,
            f"must be of type {type(default).__name__} like its default {default!r}, got {value!r}",
        )
    return value
