"""Protocol validation: defaults, seeds, and errors that name the field."""

import pytest

from openmm_rings import ParameterError
from openmm_rings.protocol.schema import (
    DEFAULT_CONSECUTIVE,
    DEFAULT_CYCLE_TOLERANCE,
    DEFAULT_REFERENCE_RINGS,
    resolve,
)

MINIMAL = {"system": {"n_rings": 4, "mean_monomers": 12, "seed": 3}, "schedule": [{"to": 0.4}]}


def _with(**sections):
    raw = {k: dict(v) if isinstance(v, dict) else v for k, v in MINIMAL.items()}
    for key, value in sections.items():
        if isinstance(value, dict) and isinstance(raw.get(key), dict):
            raw[key] = {**raw[key], **value}
        else:
            raw[key] = value
    return raw


def test_defaults_are_filled_in():
    resolved = resolve(MINIMAL)
    assert resolved["step"]["alpha"] == 0.9995
    assert resolved["step"]["ftol"] == 1e-7
    assert resolved["step"]["remap"] == "affine"
    assert resolved["initial"]["temperature"] == 1.0
    assert resolved["system"]["parameter_set"] == "M0"
    assert resolved["output"]["turning_points"] is True
    assert resolved["schedule"] == [{"to": 0.4}]


def test_missing_seed_is_drawn_and_recorded():
    raw = {"system": {"n_rings": 4}, "schedule": [{"to": 0.4}]}
    seeds = {resolve(raw)["system"]["seed"] for _ in range(5)}
    assert all(isinstance(s, int) for s in seeds) and len(seeds) > 1
    assert resolve(MINIMAL)["system"]["seed"] == 3


def test_blocks_resolve_with_defaults():
    raw = _with(
        schedule=[
            {"to": 0.4},
            {"repeat": 3, "legs": [{"to": 0.3}, {"to": 0.4}]},
            {"until": {"probes": [0.35]}, "legs": [{"to": 0.3}, {"to": 0.4}]},
        ]
    )
    schedule = resolve(raw)["schedule"]
    assert schedule[1]["repeat"] == 3
    assert schedule[2]["until"]["tolerance"] == DEFAULT_CYCLE_TOLERANCE
    assert schedule[2]["until"]["reference_rings"] == DEFAULT_REFERENCE_RINGS
    assert schedule[2]["until"]["max_cycles"] == 100
    assert schedule[2]["until"]["consecutive"] == DEFAULT_CONSECUTIVE


def test_a_tolerance_given_without_reference_rings_applies_as_given_on_one_cycle():
    until = {"probes": [0.35], "tolerance": 1e-4}
    raw = _with(schedule=[{"until": until, "legs": [{"to": 0.3}, {"to": 0.4}]}])
    rule = resolve(raw)["schedule"][0]["until"]
    assert rule["reference_rings"] is None and rule["consecutive"] == 1
    # the default rule needs fewer consecutive cycles when max_cycles leaves no room
    short = {"probes": [0.35], "max_cycles": 3}
    raw = _with(schedule=[{"until": short, "legs": [{"to": 0.3}, {"to": 0.4}]}])
    assert resolve(raw)["schedule"][0]["until"]["consecutive"] == 2


def test_integers_are_accepted_as_numbers():
    assert resolve(_with(schedule=[{"to": 1}]))["schedule"][0]["to"] == 1.0


@pytest.mark.parametrize(
    ("raw", "field"),
    [
        (_with(colour="red"), "colour"),
        (_with(step={"alpha": 1.2}), "step.alpha"),
        (_with(step={"alpha": 0.0}), "step.alpha"),
        (_with(step={"alpha": "fast"}), "step.alpha"),
        (_with(step={"alfa": 0.99}), "step.alfa"),
        (_with(step={"remap": "centres"}), "step.remap"),
        (_with(system={"n_rings": "many"}), "system.n_rings"),
        (_with(system={"n_rings": 2.5}), "system.n_rings"),
        (_with(system={"mean_monomers": 4}), "system.mean_monomers"),
        (_with(system={"parameter_set": "Q1"}), "system.parameter_set"),
        (_with(initial={"temperature": -1.0}), "initial.temperature"),
        (_with(initial={"density": 0.2, "packing_fraction": 0.5}), "initial.density"),
        (_with(output={"every": -1}), "output.every"),
        (_with(output={"turning_points": "yes"}), "output.turning_points"),
        (_with(schedule=[]), "schedule"),
        (_with(schedule=[{"to": -0.1}]), "schedule[0].to"),
        (_with(schedule=[{"to": 2.0}]), "schedule[0].to"),
        (_with(schedule=[{"too": 0.2}]), "schedule[0].too"),
        (_with(schedule=[{"repeat": 0, "legs": [{"to": 0.2}]}]), "schedule[0].repeat"),
        (_with(schedule=[{"repeat": 2, "legs": []}]), "schedule[0].legs"),
        (_with(schedule=[{"repeat": 2, "legs": [{"to": 0}]}]), "schedule[0].legs[0].to"),
        (
            _with(schedule=[{"repeat": 2, "until": {"probes": [0.2]}, "legs": [{"to": 0.2}]}]),
            "schedule[0]",
        ),
        (
            _with(schedule=[{"until": {"probes": []}, "legs": [{"to": 0.2}]}]),
            "schedule[0].until.probes",
        ),
        (
            _with(schedule=[{"until": {"probes": [0.2], "max_cycles": 3, "consecutive": 3},
                             "legs": [{"to": 0.2}]}]),
            "schedule[0].until.consecutive",
        ),
        (
            _with(schedule=[{"until": {"probes": [0.2], "reference_rings": 0},
                             "legs": [{"to": 0.2}]}]),
            "schedule[0].until.reference_rings",
        ),
        ({"system": {"n_rings": 4}}, "schedule"),
    ],
)
def test_bad_input_names_the_field(raw, field):
    with pytest.raises(ParameterError) as info:
        resolve(raw)
    assert info.value.field == field
    assert str(info.value).startswith(field)
