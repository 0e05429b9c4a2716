"""The protocol YAML schema: validation, defaults, and the resolved protocol.

A protocol file has six sections::

    name: quickstart
    system:   {parameter_set: M0, n_rings: 16, mean_monomers: 32, seed: 1}
    initial:  {packing_fraction: 0.68, temperature: 1.0, equilibration_time: 20.0}
    step:     {alpha: 0.9995, remap: affine, ftol: 1.0e-7, minimizer: {method: fire}}
    schedule: [{to: 0.30}, {repeat: 2, legs: [{to: 0.25}, {to: 0.30}]}]
    output:   {every: 10, densities: [0.28], turning_points: true, checkpoint_every: 25}

:func:`resolve` checks every field before any work starts and returns the protocol
with defaults filled in and the seed fixed (drawn at random when absent), which the
runner writes into the run directory so that the run can be repeated exactly. Errors
are :class:`~openmm_rings.errors.ParameterError` whose field is the dotted path of the
offending entry (``step.alpha``, ``schedule[1].legs[0].to``).
"""

import secrets

from openmm_rings import forcefield
from openmm_rings.errors import ParameterError

MAX_DENSITY = 1.0
"""Largest leg target accepted (monomers per sigma^2; the paper works at 0.09-0.15)."""

REMAP_MODES = ("affine", "centers")

DEFAULT_CYCLE_TOLERANCE = 2.5e-3
"""Limit-cycle criterion: largest change of P at the probes between consecutive cycles,
at :data:`DEFAULT_REFERENCE_RINGS` rings (docs/reproduction.md, "The limit-cycle rule")."""

DEFAULT_REFERENCE_RINGS = 100
"""Ring count at which :data:`DEFAULT_CYCLE_TOLERANCE` holds; above it the tolerance falls
as 1/sqrt(rings), below it stays (:meth:`.Schedule.tolerance`)."""

DEFAULT_CONSECUTIVE = 4
"""Consecutive cycles the default tolerance must hold on (fewer if max_cycles is smaller).

A rule that sets its own ``tolerance`` gets 1 consecutive cycle unless it says otherwise
(the rule as it was before ``consecutive`` existed, so older runs resume unchanged)."""

DEFAULT_MAX_CYCLES = 100

_NUMBER = (int, float)


class _Field:
    """One scalar entry: its type, default and allowed range."""

    def __init__(self, kind, default, check=None, allowed=None, choices=None):
        self.kind = kind
        self.default = default
        self.check = check
        self.allowed = allowed
        self.choices = choices

    def validate(self, value, path):
        if value is None:
            return None
        if self.kind is float and isinstance(value, _NUMBER) and not isinstance(value, bool):
            value = float(value)
        elif self.kind is bool:
            if not isinstance(value, bool):
                raise ParameterError(path, f"must be true or false, got {value!r}")
        elif not isinstance(value, self.kind) or isinstance(value, bool):
            raise ParameterError(path, f"must be {_type_name(self.kind)}, got {value!r}")
        if self.choices is not None and value not in self.choices:
            raise ParameterError(
                path, f"must be one of {', '.join(map(str, self.choices))}, got {value!r}"
            )
        if self.check is not None and not self.check(value):
            raise ParameterError(path, f"must be {self.allowed}, got {value!r}")
        return value


def _type_name(kind):
    return {int: "an integer", float: "a number", str: "a string"}.get(kind, kind.__name__)


def _positive(x):
    return x > 0


_DENSITY = _Field(float, None, lambda x: 0 < x <= MAX_DENSITY, f"in (0, {MAX_DENSITY}]")
"""Any density in a protocol: a leg target, a probe, a frame density, rho_0."""


_SECTIONS = {
    "system": {
        "parameter_set": _Field(str, "M0", choices=forcefield.available_parameter_sets()),
        "n_rings": _Field(int, None, lambda x: x >= 1, ">= 1"),
        "mean_monomers": _Field(int, None, lambda x: x >= 6, ">= 6"),
        "mean_stiffness": _Field(float, None, _positive, "> 0"),
        "size_polydispersity": _Field(float, None, lambda x: x >= 0, ">= 0"),
        "stiffness_polydispersity": _Field(
            float, None, lambda x: 0 <= x < 0.5774, "in [0, 1/sqrt3)"
        ),
        "seed": _Field(int, None, lambda x: 0 <= x < 2**63, "in [0, 2^63)"),
    },
    "initial": {
        "packing_fraction": _Field(float, None, lambda x: 0 < x < 0.9, "in (0, 0.9)"),
        "density": _DENSITY,
        "placement": _Field(str, "random", choices=("random", "lattice")),
        "temperature": _Field(float, 1.0, _positive, "> 0"),
        "equilibration_time": _Field(float, 100.0, lambda x: x >= 0, ">= 0"),
        "timestep": _Field(float, 0.005, lambda x: 0 < x <= 0.01, "in (0, 0.01]"),
        "friction": _Field(float, 1.0, _positive, "> 0"),
        "center_travel": _Field(float, 0.0, lambda x: x >= 0, ">= 0 (ring diameters; 0: off)"),
        "max_equilibration_time": _Field(float, 1e5, _positive, "> 0"),
        "platform": _Field(str, None, choices=("CUDA", "OpenCL", "Reference", "CPU")),
    },
    "step": {
        "alpha": _Field(float, 0.9995, lambda x: 0 < x < 1, "in (0, 1)"),
        "remap": _Field(str, "affine", choices=REMAP_MODES),
        "ftol": _Field(float, 1e-7, _positive, "> 0"),
        "platform": _Field(str, None, choices=("CUDA", "OpenCL", "Reference", "CPU")),
    },
    "output": {
        "every": _Field(int, 1, lambda x: x >= 0, ">= 0 (0: no periodic frames)"),
        "turning_points": _Field(bool, True),
        "jamming_frames": _Field(bool, False),
        "precise_frames": _Field(bool, True),
        "checkpoint_every": _Field(int, 50, lambda x: x >= 1, ">= 1"),
    },
}

_TOP_LEVEL = ("name", "system", "initial", "step", "schedule", "output")


def default(path):
    """The default of a scalar protocol field, by its dotted path (``"step.alpha"``)."""
    section, name = path.split(".")
    return _SECTIONS[section][name].default


def resolve(raw, minimizer_options=None):
    """Validate a protocol mapping and fill in every default.

    Parameters
    ----------
    raw : dict
        The protocol as read from YAML.
    minimizer_options : callable, optional
        ``f(dict, path) -> dict`` validating ``step.minimizer`` and filling its
        defaults; the engine's own validator when the runner calls this.

    Returns
    -------
    dict
        The resolved protocol: plain YAML-serialisable types, every key present,
        ``system.seed`` fixed.

    Raises
    ------
    ParameterError
        Naming the dotted path of the first invalid entry.
    """
    if not isinstance(raw, dict):
        raise ParameterError("protocol", "must be a mapping of sections")
    _reject_unknown(raw, _TOP_LEVEL, "protocol")
    if "schedule" not in raw:
        raise ParameterError("schedule", "is required: a list of legs ({to: density}) and blocks")
    resolved = {"name": _Field(str, "protocol").validate(raw.get("name"), "name") or "protocol"}
    for section, fields in _SECTIONS.items():
        resolved[section] = _section(raw.get(section, {}), fields, section)
    system = resolved["system"]
    if system["seed"] is None:
        system["seed"] = secrets.randbits(31)
    initial = resolved["initial"]
    if initial["density"] is not None and initial["packing_fraction"] is not None:
        raise ParameterError("initial.density", "give density or packing_fraction, not both")
    if initial["center_travel"] > 0 and initial["equilibration_time"] == 0:
        raise ParameterError("initial.equilibration_time", "must be > 0 with center_travel "
                             "(it is the interval between checks)")
    minimizer = (
        raw.get("step", {}).get("minimizer", {}) if isinstance(raw.get("step"), dict) else {}
    )
    if isinstance(minimizer, str):
        minimizer = {"method": minimizer}
    if not isinstance(minimizer, dict):
        raise ParameterError("step.minimizer", "must be a method name or a mapping of options")
    resolved["step"]["minimizer"] = (
        minimizer_options(minimizer, "step.minimizer") if minimizer_options else dict(minimizer)
    )
    resolved["schedule"] = _schedule(raw["schedule"])
    resolved["output"]["densities"] = _densities(raw.get("output", {}))
    return resolved


def _reject_unknown(mapping, known, path):
    for key in mapping:
        if key not in known:
            where = f"{path}.{key}" if path != "protocol" else str(key)
            raise ParameterError(where, f"unknown key; allowed: {', '.join(known)}")


def _section(raw, fields, path):
    if not isinstance(raw, dict):
        raise ParameterError(path, "must be a mapping")
    extra = {"minimizer"} if path == "step" else set()
    extra |= {"densities"} if path == "output" else set()
    _reject_unknown(raw, list(fields) + sorted(extra), path)
    resolved = {}
    for name, field in fields.items():
        value = field.validate(raw.get(name), f"{path}.{name}")
        resolved[name] = field.default if value is None else value
    return resolved


def _target(leg, path):
    if not isinstance(leg, dict):
        raise ParameterError(path, "must be a leg {to: density} or a block {repeat|until, legs}")
    _reject_unknown(leg, ("to",), path)
    if "to" not in leg:
        raise ParameterError(f"{path}.to", "is required: the target density of the leg")
    return {
        "to": _DENSITY.validate(leg["to"], f"{path}.to")
    }


def _schedule(raw):
    if not isinstance(raw, list) or not raw:
        raise ParameterError("schedule", "must be a non-empty list of legs and blocks")
    items = []
    for k, item in enumerate(raw):
        path = f"schedule[{k}]"
        if isinstance(item, dict) and ("repeat" in item or "until" in item):
            items.append(_block(item, path))
        else:
            items.append(_target(item, path))
    return items


def _block(raw, path):
    _reject_unknown(raw, ("repeat", "until", "legs"), path)
    if ("repeat" in raw) == ("until" in raw):
        raise ParameterError(path, "a block needs exactly one of repeat: n or until: {...}")
    legs = raw.get("legs")
    if not isinstance(legs, list) or not legs:
        raise ParameterError(f"{path}.legs", "must be a non-empty list of legs {to: density}")
    block = {"legs": [_target(leg, f"{path}.legs[{j}]") for j, leg in enumerate(legs)]}
    if "repeat" in raw:
        block["repeat"] = _Field(int, None, lambda x: x >= 1, ">= 1").validate(
            raw["repeat"], f"{path}.repeat"
        )
        if block["repeat"] is None:
            raise ParameterError(f"{path}.repeat", "must be an integer >= 1")
    else:
        block["until"] = _until(raw["until"], f"{path}.until")
    return block


def _until(raw, path):
    if not isinstance(raw, dict):
        raise ParameterError(path, "must be a mapping {probes, tolerance, max_cycles}")
    _reject_unknown(
        raw, ("probes", "tolerance", "max_cycles", "consecutive", "reference_rings"), path
    )
    probes = raw.get("probes")
    if not isinstance(probes, list) or not probes:
        raise ParameterError(f"{path}.probes", "must be a non-empty list of densities")
    tolerance = _Field(float, None, _positive, "> 0").validate(
        raw.get("tolerance"), f"{path}.tolerance"
    )
    max_cycles = _Field(int, None, lambda x: x >= 2, ">= 2").validate(
        raw.get("max_cycles"), f"{path}.max_cycles"
    )
    max_cycles = DEFAULT_MAX_CYCLES if max_cycles is None else max_cycles
    consecutive = _Field(
        int, None, lambda x: 1 <= x < max_cycles, f">= 1 and < max_cycles ({max_cycles})"
    ).validate(raw.get("consecutive"), f"{path}.consecutive")
    reference = _Field(int, None, lambda x: x >= 1, ">= 1").validate(
        raw.get("reference_rings"), f"{path}.reference_rings"
    )
    if tolerance is None:
        tolerance = DEFAULT_CYCLE_TOLERANCE
        reference = DEFAULT_REFERENCE_RINGS if reference is None else reference
        if consecutive is None:
            consecutive = min(DEFAULT_CONSECUTIVE, max_cycles - 1)
    return {
        "probes": [_DENSITY.validate(p, f"{path}.probes[{j}]") for j, p in enumerate(probes)],
        "tolerance": tolerance,
        "max_cycles": max_cycles,
        "consecutive": 1 if consecutive is None else consecutive,
        "reference_rings": reference,
    }


def _densities(raw_output):
    values = raw_output.get("densities", []) if isinstance(raw_output, dict) else []
    if not isinstance(values, list):
        raise ParameterError("output.densities", "must be a list of densities")
    return [_DENSITY.validate(v, f"output.densities[{j}]") for j, v in enumerate(values)]
